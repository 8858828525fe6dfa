#include "sabci/robot/pick_place.hpp"

#include <cmath>

#include "sabci/robot/arm_task.hpp"

namespace sabci::robot {

using kinematics::Elbow;

std::size_t PickPlacePlan::moves() const {
  std::size_t n = 0;
  for (const auto& s : steps) n += s.kind == PlanStep::Kind::kMove;
  return n;
}

namespace {

struct Segment {
  std::string label;
  Eigen::Vector3d to;
  PlanStep::Kind after = PlanStep::Kind::kMove;  // a gripper action after reaching `to`
};

Result<PickPlacePlan> planWith(const kinematics::CgaIk& ik, const Arm& arm, const Eigen::Vector3d& start,
                               const std::vector<Segment>& segments, double step_mm, Elbow elbow) {
  PickPlacePlan plan;
  plan.elbow = elbow;
  Eigen::Vector3d from = start;
  for (const Segment& seg : segments) {
    const double length = (seg.to - from).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(length / step_mm)));
    for (int i = 1; i <= n; ++i) {
      const Eigen::Vector3d p = from + (seg.to - from) * (static_cast<double>(i) / n);
      auto sol = ik.solve(p, elbow);
      if (!sol) return makeError(sol.error().code, seg.label + ": " + sol.error().message);
      if (Status ok = arm.checkGoal(sol->urdf_q, 0.0); !ok)
        return makeError(ok.error().code, seg.label + ": " + ok.error().message);
      plan.steps.push_back({PlanStep::Kind::kMove, seg.label, p, sol->urdf_q, i == n});
    }
    if (seg.after != PlanStep::Kind::kMove) plan.steps.push_back({seg.after, seg.label, seg.to, {}, true});
    from = seg.to;
  }
  return plan;
}

}  // namespace

Result<PickPlacePlan> planPickPlace(const kinematics::CgaIk& ik, const Arm& arm, const Eigen::Vector3d& start,
                                    const Eigen::Vector2d& disk, const Eigen::Vector2d& target,
                                    const PickPlaceSettings& s) {
  const double grip_z = s.table_z_mm + s.disk_height_mm / 2.0;  // tool point at the disk's mid-height
  const double above_z = s.table_z_mm + s.approach_mm;
  const std::vector<Segment> segments{
      {"approach disk", {disk.x(), disk.y(), above_z}, PlanStep::Kind::kOpenGripper},
      {"descend to disk", {disk.x(), disk.y(), grip_z}, PlanStep::Kind::kCloseGripper},
      {"lift disk", {disk.x(), disk.y(), above_z}},
      {"move above target", {target.x(), target.y(), above_z}},
      {"descend to target", {target.x(), target.y(), grip_z}, PlanStep::Kind::kOpenGripper},
      {"lift", {target.x(), target.y(), above_z}},
      {"home", s.home_mm},
  };
  auto up = planWith(ik, arm, start, segments, s.step_mm, Elbow::kUp);
  if (up) return up;
  auto down = planWith(ik, arm, start, segments, s.step_mm, Elbow::kDown);
  return down ? down : up;
}

Status executePlan(Arm& arm, const PickPlacePlan& plan, double speed_dps) {
  for (const TaskStep& step : planSteps(plan, speed_dps)) {  // the steps a run's ArmTask runs as events
    Status s = step.send(arm);
    if (s) s = waitUntilReached(arm, time::Nanos::zero(), step.tolerance_ticks);
    if (!s) return makeError(s.error().code, step.label + ": " + s.error().message);
  }
  return {};
}

}  // namespace sabci::robot
