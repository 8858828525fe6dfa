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

Result<std::vector<GeometryReading>> checkGeometry(Arm& arm, const kinematics::CgaIk& ik,
                                                   const std::vector<GeometryPose>& poses, double speed) {
  std::vector<GeometryReading> out;
  // every pose is solved before the arm moves: a pose it cannot reach refuses the whole check
  // (a pose near the table is approached from 80 mm above it, so that no joint-space move sweeps
  // through the table)
  constexpr double kNearTable = 50.0, kApproach = 80.0;
  std::vector<kinematics::IkSolution> sol, above;
  for (const auto& p : poses) {
    auto s = ik.solveAny(p.target_mm);
    if (!s) return makeError(s.error().code, p.name + ": " + s.error().message);
    sol.push_back(*s);
    const Eigen::Vector3d up = p.target_mm + Eigen::Vector3d(0, 0, p.target_mm.z() < kNearTable ? kApproach : 0.0);
    auto a = ik.solveAny(up);
    if (!a) return makeError(a.error().code, p.name + " (approached from above): " + a.error().message);
    above.push_back(*a);
  }
  auto held = [&](const Error& e) -> Error {
    arm.holdWhereItIs();
    return e;
  };
  if (auto st = arm.connect(); !st) return held(st.error());
  if (auto st = arm.setTorque(true); !st) return held(st.error());
  if (auto st = arm.home(speed); !st) return held(st.error());
  if (auto st = arm.waitUntilReached(); !st) return held(st.error());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const bool near_table = poses[i].target_mm.z() < kNearTable;
    if (near_table) {
      if (auto st = arm.moveJoints(above[i].urdf_q, 0.0, speed); !st) return held(st.error());
      if (auto st = arm.waitUntilReached(); !st) return held(st.error());
    }
    if (auto st = arm.moveJoints(sol[i].urdf_q, 0.0, speed); !st) return held(st.error());
    if (auto st = arm.waitUntilReached(); !st) return held(st.error());
    auto q = arm.readJoints();
    if (!q) return held(q.error());
    GeometryReading r;
    r.pose = poses[i];
    r.commanded = sol[i].urdf_q;
    r.read = *q;
    r.predicted_mm = arm.model().effector(*q);
    r.tracking_mm = (r.predicted_mm - poses[i].target_mm).norm();
    out.push_back(r);
    if (near_table) {  // back up before the next pose
      if (auto st = arm.moveJoints(above[i].urdf_q, 0.0, speed); !st) return held(st.error());
      if (auto st = arm.waitUntilReached(); !st) return held(st.error());
    }
  }
  if (auto st = arm.home(speed); !st) return held(st.error());
  if (auto st = arm.waitUntilReached(); !st) return held(st.error());
  return out;
}

}  // namespace sabci::robot
