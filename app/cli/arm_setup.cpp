#include "arm_setup.hpp"

#include "sabci/common/paths.hpp"

namespace sabci::cli {

ArmSetup loadArmSetup(const Args& args) {
  rig::Rig r = rig::loadRig(args.get("rig") ? std::filesystem::path(*args.get("rig")) : paths::defaultRig());
  if (const auto urdf = args.get("urdf")) r.urdf = *urdf;
  return ArmSetup{r, kinematics::ArmModel::fromUrdfFile(r.urdf)};
}

}  // namespace sabci::cli
