#pragma once
// The arm model and servo map a kinematics/robot command uses: --urdf, else the rig's URDF.
#include <memory>
#include <string>

#include "cli.hpp"
#include "sabci/kinematics/arm_model.hpp"
#include "sabci/rig/rig.hpp"

namespace sabci::cli {

struct ArmSetup {
  rig::Rig rig;
  kinematics::ArmModel model;
};

ArmSetup loadArmSetup(const Args& args);  // throws LoadError (exit 2)

}  // namespace sabci::cli
