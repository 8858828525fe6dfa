#include "sabci/robot/geometry_check.hpp"

#include <algorithm>
#include <cmath>

namespace sabci::robot {

std::vector<GeometryPose> geometryPoses(const kinematics::CgaIk& ik, double clearance_mm) {
  constexpr double kTable = -49.0;  // the table surface below the robot's origin (paper: base 49 mm above it)
  const double z = kTable + clearance_mm;
  std::vector<GeometryPose> p{{"home", {0.0, 155.5, 284.3}}, {"target", {0.0, 300.0, z}}};
  const Eigen::Vector2d from(0.0, 300.0);
  const std::pair<const char*, Eigen::Vector2d> corners[] = {
      {"table far left", {-200, 400}}, {"table far right", {200, 400}}, {"table near left", {-200, 0}}, {"table near right", {200, 0}}};
  for (const auto& [name, corner] : corners) {
    const double length = (corner - from).norm();
    Eigen::Vector2d best = from;
    for (double d = 1.0; d <= length; d += 1.0) {
      const Eigen::Vector2d q = from + (corner - from) * (d / length);
      if (!ik.solveAny({q.x(), q.y(), z})) break;
      best = q;
    }
    if ((best - from).norm() >= 10.0) p.push_back({name, {std::round(best.x()), std::round(best.y()), z}});
  }
  return p;
}

Result<GeometryPlan> planGeometry(const kinematics::CgaIk& ik, const std::vector<GeometryPose>& poses) {
  // a pose near the table is approached from 80 mm above it, so that no joint-space move sweeps
  // through the table
  constexpr double kNearTable = 50.0, kApproach = 80.0;
  GeometryPlan plan;
  plan.poses = poses;
  for (const auto& p : poses) {
    auto s = ik.solveAny(p.target_mm);
    if (!s) return makeError(s.error().code, p.name + ": " + s.error().message);
    plan.at.push_back(*s);
    const bool near_table = p.target_mm.z() < kNearTable;
    const Eigen::Vector3d up = p.target_mm + Eigen::Vector3d(0, 0, near_table ? kApproach : 0.0);
    auto a = ik.solveAny(up);
    if (!a) return makeError(a.error().code, p.name + " (approached from above): " + a.error().message);
    plan.above.push_back(near_table ? *a : *s);
  }
  return plan;
}

Result<std::vector<GeometryReading>> checkGeometry(Arm& arm, const kinematics::CgaIk& ik,
                                                   const std::vector<GeometryPose>& poses, double speed) {
  auto plan = planGeometry(ik, poses);
  if (!plan) return plan.error();
  return checkGeometry(arm, *plan, speed);
}

Result<std::vector<GeometryReading>> checkGeometry(Arm& arm, const GeometryPlan& plan, double speed,
                                                   const AtPose& at_pose) {
  std::vector<GeometryReading> out;
  // every failure holds the arm where it is (behind the stop latch when a stop is engaged)
  auto held = [&](const Error& e) -> Error {
    arm.holdWhereItIs();
    return e;
  };
  auto go = [&](const kinematics::ArmAngles& q) -> Status {
    if (auto st = arm.moveJoints(q, 0.0, speed); !st) return st;
    return waitUntilReached(arm);
  };
  if (auto st = arm.connect(); !st) return held(st.error());
  if (auto st = arm.setTorque(true); !st) return held(st.error());
  if (auto st = arm.home(speed); !st) return held(st.error());
  if (auto st = waitUntilReached(arm); !st) return held(st.error());
  for (std::size_t i = 0; i < plan.poses.size(); ++i) {
    const bool approach = plan.above[i].urdf_q != plan.at[i].urdf_q;
    if (approach)
      if (auto st = go(plan.above[i].urdf_q); !st) return held(st.error());
    if (auto st = go(plan.at[i].urdf_q); !st) return held(st.error());
    auto q = arm.readJoints();
    if (!q) return held(q.error());
    GeometryReading r;
    r.pose = plan.poses[i];
    r.commanded = plan.at[i].urdf_q;
    r.read = *q;
    r.predicted_mm = arm.model().effector(*q);
    r.tracking_mm = (r.predicted_mm - plan.poses[i].target_mm).norm();
    out.push_back(r);
    if (at_pose)
      if (auto st = at_pose(r, i); !st) return held(st.error());
    if (approach)  // back up before the next pose
      if (auto st = go(plan.above[i].urdf_q); !st) return held(st.error());
  }
  if (auto st = arm.home(speed); !st) return held(st.error());
  if (auto st = waitUntilReached(arm); !st) return held(st.error());
  return out;
}

}  // namespace sabci::robot
