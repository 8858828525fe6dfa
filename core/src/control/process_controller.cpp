#include "sabci/control/process_controller.hpp"

#include <cmath>
#include <sstream>

#include "sabci/common/log.hpp"

namespace sabci::control {

Axis nextAxis(Axis a) {
  switch (a) {
    case Axis::kY:
      return Axis::kZ;
    case Axis::kZ:
      return Axis::kX;
    case Axis::kX:
      return Axis::kY;
  }
  return Axis::kY;
}

ProcessController::ProcessController(robot::Arm& arm, time::Clock& clock, Eigen::Vector3d home_mm,
                                     std::optional<Eigen::Vector3d> target_mm, double step_mm)
    : arm_(arm), clock_(clock), home_(home_mm), position_(home_mm), target_(target_mm), step_(step_mm),
      task_(arm, clock) {}

void ProcessController::prepare(Done done) {
  protocol::ActionReport r;
  r.task.kind = protocol::ActionKind::kHome;
  r.start_s = clock_.nowSeconds();
  axis_ = Axis::kY;
  rests_ = 0;
  const Eigen::Vector3d home = home_;
  task_.start({{"home", [home](robot::Arm& a) { return a.moveTo(home); }}},
              [this, r, done = std::move(done)](Status s) mutable {
                r.ok = r.moved = s.ok();
                if (!s) r.error = s.error().message;
                position_ = home_;
                pose_known_ = s.ok();
                r.axis_before = r.axis_after = axis_;
                r.distance_before_mm = r.distance_after_mm = distance();
                r.end_s = clock_.nowSeconds();
                done(std::move(r));
              });
}

void ProcessController::act(int trial, Decision decision, Done done) {
  protocol::ActionReport r;
  r.trial = trial;
  r.decision = decision;
  r.start_s = clock_.nowSeconds();
  r.axis_before = axis_;
  r.distance_before_mm = distance();
  auto finish = [&](protocol::ActionReport& rep) {
    rep.axis_after = axis_;
    rep.distance_after_mm = distance();
    rep.end_s = clock_.nowSeconds();
    done(std::move(rep));
  };
  if (decision == MiClass::kLeftHand || decision == MiClass::kRightHand) {
    rests_ = 0;
    const double sign = decision == MiClass::kRightHand ? 1.0 : -1.0;
    if (!pose_known_) {  // after a fault: from the pose read back, or not at all
      auto q = arm_.readJoints();
      if (!q) {
        r.ok = false;
        r.task.kind = protocol::ActionKind::kStepRefused;
        r.error = "refused: the arm's joints cannot be read (" + q.error().message + ")";
        return finish(r);
      }
      position_ = arm_.model().effector(*q);
      pose_known_ = true;
    }
    Eigen::Vector3d goal = position_;
    goal[static_cast<int>(axis_)] += sign * step_;
    r.task.kind = protocol::ActionKind::kStep;
    r.task.axis = axis_;
    r.task.step_mm = sign * step_;
    const std::string label = text(r.task);
    // IK, limits and workspace are checked before any byte leaves
    task_.start({{label, [goal](robot::Arm& a) { return a.moveTo(goal); }}},
                [this, trial, goal, r, label, done = std::move(done)](Status s) mutable {
                  if (s) {
                    position_ = goal;
                    r.moved = true;
                  } else {
                    r.ok = false;
                    // the step's label is the task's name: the report carries the reason only
                    const std::string& m = s.error().message;
                    r.error = m.rfind(label + ": ", 0) == 0 ? m.substr(label.size() + 2) : m;
                    log::info("control", "trial ", trial, ": ", label, " refused: ", r.error);
                    // after a fault (the arm held part-way) the next step starts from where it really is
                    if (s.error().code != ErrorCode::kRefused && s.error().code != ErrorCode::kUnreachable)
                      pose_known_ = false;
                  }
                  r.axis_after = axis_;
                  r.distance_after_mm = distance();
                  r.end_s = clock_.nowSeconds();
                  done(std::move(r));
                });
    return;
  }
  if (decision == MiClass::kRest) {
    if (++rests_ == 2) {
      const Axis before = axis_;
      axis_ = nextAxis(axis_);
      rests_ = 0;
      r.task.kind = protocol::ActionKind::kAxisChange;
      r.task.axis = before;
      r.task.to_axis = axis_;
    } else {
      r.task.kind = protocol::ActionKind::kHold;
    }
  } else {
    rests_ = 0;
    r.task.kind = protocol::ActionKind::kHoldNoDecision;
  }
  finish(r);
}

}  // namespace sabci::control
