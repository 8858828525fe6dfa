#pragma once
// Arm geometry a lab can trust (issue 19, item 4): the arm is moved to known poses (the paper's
// home [0, 155.5, 284.3] mm, the paper's target [0, 300, -49] mm raised by a clearance, and the
// farthest points of the camera's table field it reaches towards each corner), the joint angles
// are read back, and forward kinematics of the read-back angles over the URDF gives where the
// effector should be. The experimenter measures where it is; a difference beyond a few mm means
// the URDF's lengths are not this arm's (HACKING.md, "Measuring the arm").
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/kinematics/cga_ik.hpp"
#include "sabci/robot/arm.hpp"

namespace sabci::robot {

struct GeometryPose {
  std::string name;
  Eigen::Vector3d target_mm;
};

// home, the paper's target (at `clearance_mm` above the table) and the reachable table corners:
// along the line from the target towards each corner of the camera's table field (x in
// [-200, 200], y in [0, 400] mm), the farthest point the IK reaches (1 mm steps), at that height.
std::vector<GeometryPose> geometryPoses(const kinematics::CgaIk& ik, double clearance_mm = 20.0);

struct GeometryReading {
  GeometryPose pose;
  kinematics::ArmAngles commanded{}, read{};  // URDF angles of J0, J2, J3
  Eigen::Vector3d predicted_mm = Eigen::Vector3d::Zero();  // FK of the read-back angles
  double tracking_mm = 0;  // |predicted - target|: how far the servos stopped from the goal
};

// Every pose solved (and approached from above near the table) before the arm moves: a pose it
// cannot reach refuses the whole check. What checkGeometry moves through.
struct GeometryPlan {
  std::vector<GeometryPose> poses;
  std::vector<kinematics::IkSolution> at, above;
};
Result<GeometryPlan> planGeometry(const kinematics::CgaIk& ik, const std::vector<GeometryPose>& poses);

// Told at each pose while the arm is there (the experimenter measures it); an error ends the
// check (held) with that error.
using AtPose = std::function<Status(const GeometryReading&, std::size_t index)>;

// Connects, homes, visits every pose (each reached, then read back) and returns home. On any
// error the arm is held where it is and the error returned (with the readings so far lost to the
// caller: a check is repeated, not resumed).
Result<std::vector<GeometryReading>> checkGeometry(Arm& arm, const GeometryPlan& plan, double speed_dps = 0.0,
                                                   const AtPose& at_pose = {});
Result<std::vector<GeometryReading>> checkGeometry(Arm& arm, const kinematics::CgaIk& ik,
                                                   const std::vector<GeometryPose>& poses, double speed_dps = 0.0);

}  // namespace sabci::robot
