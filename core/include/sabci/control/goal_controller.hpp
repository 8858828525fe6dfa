#pragma once
// The goal-selection BCI (paper section 3.5): at decision time the camera's frame is located
// (markers -> homography -> disk and target centroids in the robot frame); RHIM picks the disk
// and places it on the target with the greater x, LHIM on the one with the smaller x, then the
// arm returns home; REST (and NONE) stays home. The whole pick-and-place is planned and checked
// before the first command; a failed location or an unreachable plan is refused with the reason.
#include <functional>

#include "sabci/kinematics/cga_ik.hpp"
#include "sabci/protocol/session_ports.hpp"
#include "sabci/robot/arm.hpp"
#include "sabci/robot/arm_task.hpp"
#include "sabci/robot/pick_place.hpp"
#include "sabci/vision/camera.hpp"
#include "sabci/vision/locator.hpp"
#include "sabci/vision/sight.hpp"

namespace sabci::control {

class GoalController final : public protocol::Controller {
 public:
  // `sight`: the run's camera and its one locator (the device monitor looks with it between decisions).
  GoalController(robot::Arm& arm, vision::Sight& sight, time::Clock& clock, robot::PickPlaceSettings settings = {});

  Bci bci() const override { return Bci::kGoalSelection; }
  void prepare(Done done) override;
  void act(int trial, Decision decision, Done done) override;
  void cancel() override { task_.cancel(); }

  // What the camera saw at each decision (vision log, snapshots, GUI).
  std::function<void(int trial, const vision::Frame&, const vision::LocateResult&)> on_vision;
  // A pick-and-place finished (the simulated experimenter reshuffles the items then).
  std::function<void(int trial)> on_task_done;

 private:
  robot::Arm& arm_;
  vision::Sight& sight_;
  time::Clock& clock_;
  kinematics::CgaIk ik_;
  robot::PickPlaceSettings settings_;
  robot::ArmTask task_;
};

}  // namespace sabci::control
