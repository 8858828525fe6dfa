#include "sabci/robot/arm_task.hpp"

namespace sabci::robot {

std::vector<TaskStep> planSteps(const PickPlacePlan& plan, double speed_dps) {
  std::vector<TaskStep> steps;
  steps.reserve(plan.steps.size());
  for (const PlanStep& p : plan.steps) {
    if (p.kind == PlanStep::Kind::kMove) {
      // Between samples of a segment, move on once near; at its end, settle (as executePlan).
      steps.push_back({p.label, [q = p.urdf_q, speed_dps](Arm& a) { return a.moveJoints(q, 0.0, speed_dps); },
                       p.segment_end ? 0 : 12});
    } else {
      const bool close = p.kind == PlanStep::Kind::kCloseGripper;
      steps.push_back({p.label, [close](Arm& a) { return a.gripper(close); }, 0});
    }
  }
  return steps;
}

void ArmTask::start(std::vector<TaskStep> steps, std::function<void(Status)> done) {
  cancel();
  steps_ = std::move(steps);
  done_ = std::move(done);
  at_ = 0;
  running_ = true;
  next();
}

void ArmTask::cancel() {
  if (!running_) return;
  running_ = false;
  clock_.cancel(poll_event_);
  done_ = nullptr;
}

void ArmTask::next() {
  if (at_ >= steps_.size()) {
    end({});
    return;
  }
  const TaskStep& step = steps_[at_];
  if (Status s = step.send(arm_); !s) {
    end(makeError(s.error().code, step.label + ": " + s.error().message));
    return;
  }
  wait_ = arm_.beginWait(time::Nanos::zero(), step.tolerance_ticks);
  poll_event_ = clock_.scheduleIn(arm_.settings().poll_period, [this] { poll(); });
}

void ArmTask::poll() {
  if (!running_) return;
  auto reached = arm_.pollWait(wait_);
  if (!reached) {
    end(makeError(reached.error().code, steps_[at_].label + ": " + reached.error().message));
    return;
  }
  if (*reached) {
    ++at_;
    next();
    return;
  }
  poll_event_ = clock_.scheduleIn(arm_.settings().poll_period, [this] { poll(); });
}

void ArmTask::end(Status s) {
  running_ = false;
  auto done = std::move(done_);
  done_ = nullptr;
  if (done) done(std::move(s));
}

}  // namespace sabci::robot
