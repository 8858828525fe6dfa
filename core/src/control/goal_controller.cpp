#include "sabci/control/goal_controller.hpp"

#include "sabci/common/log.hpp"

namespace sabci::control {

GoalController::GoalController(robot::Arm& arm, vision::Sight& sight, time::Clock& clock,
                               robot::PickPlaceSettings settings)
    : arm_(arm), sight_(sight), clock_(clock), ik_(arm.model()), settings_(settings),
      task_(arm, clock) {}

void GoalController::prepare(Done done) {
  protocol::ActionReport r;
  r.task.kind = protocol::ActionKind::kHome;
  r.start_s = clock_.nowSeconds();
  const Eigen::Vector3d home = settings_.home_mm;
  task_.start({{"gripper open", [](robot::Arm& a) { return a.gripper(false); }},
               {"home", [home](robot::Arm& a) { return a.moveTo(home); }}},
              [this, r, done = std::move(done)](Status s) mutable {
                r.ok = r.moved = s.ok();
                if (!s) r.error = s.error().message;
                r.end_s = clock_.nowSeconds();
                done(std::move(r));
              });
}

void GoalController::act(int trial, Decision decision, Done done) {
  protocol::ActionReport r;
  r.trial = trial;
  r.decision = decision;
  r.start_s = clock_.nowSeconds();
  auto finish = [&](protocol::ActionReport& rep) {
    rep.end_s = clock_.nowSeconds();
    done(std::move(rep));
  };
  if (decision != MiClass::kLeftHand && decision != MiClass::kRightHand) {
    r.task.kind = protocol::ActionKind::kStayHome;
    return finish(r);
  }
  const bool right = decision == MiClass::kRightHand;
  r.task.kind = protocol::ActionKind::kPickPlace;
  r.task.side = right ? protocol::Side::kRight : protocol::Side::kLeft;

  auto look = sight_.look();
  if (!look) {
    r.ok = false;
    r.error = "camera: " + look.error().message;
    return finish(r);
  }
  const vision::LocateResult& loc = look->located;
  if (on_vision) on_vision(trial, look->frame, loc);
  r.numbers["reprojection_error_px"] = loc.reprojection_error_px;
  if (!loc.ok) {
    r.ok = false;
    r.error = "vision: " + loc.error;
    return finish(r);
  }
  const std::string& target_name = right ? loc.right_target : loc.left_target;
  const vision::ItemDetection& target = target_name == "red" ? loc.red : loc.green;
  if (!loc.disk.found || target_name.empty() || !target.found) {
    r.ok = false;
    r.error = !loc.disk.found ? "vision: disk not found: " + loc.disk.problem : "vision: targets not found";
    return finish(r);
  }
  r.task.target_colour = target_name;
  r.numbers["disk_x_mm"] = loc.disk.robot_mm.x();
  r.numbers["disk_y_mm"] = loc.disk.robot_mm.y();
  r.numbers["target_x_mm"] = target.robot_mm.x();
  r.numbers["target_y_mm"] = target.robot_mm.y();

  // the plan starts where the arm really is; if that cannot be read, nothing is planned or sent
  auto start = arm_.readJoints();
  if (!start) {
    r.ok = false;
    r.error = "refused: the arm's joints cannot be read (" + start.error().message + ")";
    log::warn("control", "trial ", trial, ": ", text(r.task), " ", r.error);
    return finish(r);
  }
  const Eigen::Vector3d from = arm_.model().effector(*start);
  auto plan = robot::planPickPlace(ik_, arm_, from, loc.disk.robot_mm, target.robot_mm, settings_);
  if (!plan) {
    r.ok = false;
    r.error = "refused: " + plan.error().message;
    log::info("control", "trial ", trial, ": ", text(r.task), " ", r.error);
    return finish(r);
  }
  r.moved = true;
  task_.start(robot::planSteps(*plan), [this, trial, r, done = std::move(done)](Status s) mutable {
    if (!s) {
      r.ok = false;
      r.error = s.error().message;
    } else if (on_task_done) {
      on_task_done(trial);
    }
    r.end_s = clock_.nowSeconds();
    done(std::move(r));
  });
}

}  // namespace sabci::control
