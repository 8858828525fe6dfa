#pragma once
// A robot task as events on the run's clock (no nested event loop): a list of steps, each one
// command to the arm (a move, the gripper), then the arm's wait polled once per poll period on
// the clock (Arm::beginWait/pollWait). The session's timeline, the EEG, the recording and the
// display run on between polls. `done` is told the outcome from a clock event: ok after the last
// step is reached, or the first error (a refused goal sends nothing; a fault has held the arm),
// prefixed with the step's label. cancel() sends nothing more (the arm ends the segment it is on).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sabci/robot/arm.hpp"
#include "sabci/robot/pick_place.hpp"
#include "sabci/time/clock.hpp"

namespace sabci::robot {

struct TaskStep {
  std::string label;                   // "home", "approach disk", ...
  std::function<Status(Arm&)> send;    // one command; returns at once
  int tolerance_ticks = 0;             // "reached" (0: the arm's setting)
};

// The steps of a checked pick-and-place plan (robot/pick_place), as executePlan runs them.
std::vector<TaskStep> planSteps(const PickPlacePlan& plan, double speed_dps = 0.0);

class ArmTask {
 public:
  ArmTask(Arm& arm, time::Clock& clock) : arm_(arm), clock_(clock) {}
  ~ArmTask() { cancel(); }
  ArmTask(const ArmTask&) = delete;
  ArmTask& operator=(const ArmTask&) = delete;

  // Starts the steps (a task still running is cancelled first). The first command leaves now,
  // on the calling thread (the clock's).
  void start(std::vector<TaskStep> steps, std::function<void(Status)> done);
  void cancel();
  bool running() const { return running_; }

 private:
  void next();
  void poll();
  void end(Status s);
  Arm& arm_;
  time::Clock& clock_;
  std::vector<TaskStep> steps_;
  std::size_t at_ = 0;
  Arm::Wait wait_;
  std::function<void(Status)> done_;
  time::EventId poll_event_ = 0;
  bool running_ = false;
};

}  // namespace sabci::robot
