#pragma once
// The goal-selection BCI's task (paper section 3.5): pick the disk and place it on a target,
// then return home. Approach above the disk, descend, grip, lift, move above the target,
// descend, release, lift, home; every move is a straight Cartesian segment sampled every
// `step_mm` through the CGA IK with one elbow configuration throughout. The whole plan is
// checked (IK, joint limits, workspace) before the first command, and refused with the reason
// of the first waypoint that fails.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/kinematics/cga_ik.hpp"
#include "sabci/robot/arm.hpp"

namespace sabci::robot {

struct PickPlaceSettings {
  double table_z_mm = -49.0;
  double disk_height_mm = 6.0;   // the paper's disk: radius 13 mm, 6 mm high
  double approach_mm = 60.0;     // height above the table for moves between disk and target
  double step_mm = 10.0;         // Cartesian sampling of every segment
  Eigen::Vector3d home_mm{0.0, 155.5, 284.3};
};

struct PlanStep {
  enum class Kind { kMove, kOpenGripper, kCloseGripper };
  Kind kind = Kind::kMove;
  std::string label;  // "approach disk", "descend", ...
  Eigen::Vector3d target_mm = Eigen::Vector3d::Zero();
  kinematics::ArmAngles urdf_q{};
  bool segment_end = false;  // last sample of a segment: wait for it precisely
};

struct PickPlacePlan {
  std::vector<PlanStep> steps;
  kinematics::Elbow elbow = kinematics::Elbow::kUp;
  std::size_t moves() const;
};

Result<PickPlacePlan> planPickPlace(const kinematics::CgaIk& ik, const Arm& arm, const Eigen::Vector3d& start_mm,
                                    const Eigen::Vector2d& disk_xy_mm, const Eigen::Vector2d& target_xy_mm,
                                    const PickPlaceSettings& settings = {});
// Runs a checked plan; stops at the first error (the arm holds where it is).
Status executePlan(Arm& arm, const PickPlacePlan& plan, double speed_dps = 0.0);

}  // namespace sabci::robot
