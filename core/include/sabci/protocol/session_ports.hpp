#pragma once
// What the session engine talks to (docs/architecture.md, data flow): observers that record or show
// the run (recorder, GUI, LSL markers, the simulated participant), the controller that turns a
// decision into robot action (core/control), and whoever states the participant's intent in
// uncued goal-selection runs (the experimenter's prompt, or the simulated participant).
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sabci/common/vocabulary.hpp"
#include "sabci/eeg/eeg_source.hpp"

namespace sabci::protocol {

// One entry of `_events.tsv` (CLI.md: trial_type baseline, cross, beep, stimulus, decision,
// intent, action, pause, resume, abort, device_fault, device_recovered). Onsets are seconds on the session clock, which starts
// with the recording.
struct SessionEvent {
  std::int64_t id = 0;  // unique in the run, for the displayed onset reported later
  double onset_s = 0;
  double duration_s = 0;
  EventType type{};
  std::string value;  // the cue, decision, intent or task as written in the log ("LHIM", "step y+10"), or empty
  int trial = 0;      // 1-based stimulus number, 0 outside trials
  Cue cue;            // a stimulus: what it shows (`value` is its name)
};

// The classification of one stimulus (a row of `_decisions.tsv`).
struct TrialDecision {
  int trial = 0;
  double onset_s = 0;    // stimulus onset
  Cue cue;                        // a class, or IMAGINE when uncued
  std::optional<MiClass> intent;  // uncued goal selection: the participant's stated class
  Decision decision;
  std::vector<PairVotes> pairs;
  std::string rejected;  // the artefact gate's reason (decision NONE), empty when not rejected
  std::string adapted;   // what an adaptive decoder changed after the trial (adaptation.hpp), empty: nothing
};

// What the controller did with a decision.
// What a controller did with a decision: the process-control BCI's steps, holds and axis
// changes (paper section 3.4), the goal-selection BCI's pick-and-place (section 3.5), and the
// set-up of either. Typed; text() gives the words the events and the robot log record.
enum class ActionKind : std::uint8_t {
  kNone,            // no arm on the rig: the decision is recorded, nothing moves
  kHome,            // the set-up: to the start position
  kStep,            // one step of `step_mm` (signed) along `axis`
  kStepRefused,     // a step that could not be planned (the joints could not be read)
  kHold,            // one REST: the effector stays
  kHoldNoDecision,  // no decision (a tie): the effector stays
  kAxisChange,      // two RESTs in a row: from `axis` to `to_axis`
  kStayHome,        // goal selection: REST or no decision
  kPickPlace,       // goal selection: the disk to the `side` target (its colour once located)
};
enum class Side : std::uint8_t { kLeft, kRight };
struct ActionTask {
  ActionKind kind = ActionKind::kNone;
  std::optional<Axis> axis, to_axis;
  double step_mm = 0;
  Side side = Side::kLeft;
  std::string target_colour;  // kPickPlace: "red" or "green", empty until located
  bool operator==(const ActionTask&) const = default;
};
// "none", "home", "step y+10", "step refused", "hold", "hold (no decision)", "axis y->z", "stay home",
// "pick-place right", "pick-place left (red)".
std::string text(const ActionTask& t);

struct ActionReport {
  int trial = 0;
  Decision decision;
  ActionTask task;
  bool moved = false;
  bool ok = true;
  std::string error;  // refused / failed, with the reason
  double start_s = 0, end_s = 0;
  // process control: the effector's distance to the target before and after, and the axis
  double distance_before_mm = -1, distance_after_mm = -1;
  std::optional<Axis> axis_before, axis_after;
  std::map<std::string, double> numbers;  // extra figures for the logs (e.g. homography residual)
};

class SessionObserver {
 public:
  virtual ~SessionObserver() = default;
  // The session starts: the run's clock reads 0 (session zero) and every time from here on,
  // from any part of the run, is session time.
  virtual void onStarted() {}
  virtual void onEvent(const SessionEvent&) {}
  // The onset at which the stimulus frame was actually shown (after the buffer swap).
  virtual void onDisplayed(std::int64_t /*event_id*/, double /*displayed_s*/) {}
  virtual void onEeg(const eeg::EegChunk&) {}
  virtual void onDecision(const TrialDecision&) {}
  virtual void onAction(const ActionReport&) {}
  // The run is over (finished or aborted); `end_s` is where the recording ends.
  virtual void onFinished(double /*end_s*/, bool /*aborted*/) {}
};

// Turns a decision into robot action, as events on the run's clock: a task is *started* and its
// end is told through `done` (from a clock event, or at once when nothing moves); the clock, and
// with it the EEG, the recording and the display, runs on while the robot moves.
class Controller {
 public:
  using Done = std::function<void(ActionReport)>;
  virtual ~Controller() = default;
  virtual Bci bci() const = 0;
  // Before the baseline: bring the robot to its starting state.
  virtual void prepare(Done done) = 0;
  // Act on one decision.
  virtual void act(int trial, Decision decision, Done done) = 0;
  // The run ends during a task (an abort): nothing more of it is sent (the arm ends the segment
  // it is on and stays there) and its `done` is never called. The emergency stop is the arm's.
  virtual void cancel() = 0;
};

class IntentSource {
 public:
  virtual ~IntentSource() = default;
  // After the decision of `trial`, before the robot acts: ask for the class the participant
  // intended. Never blocks: the answer comes back through SessionEngine::answerIntent (from any
  // thread, at once or much later) while EEG keeps being read, recorded, decoded and shown.
  virtual void askIntent(int trial) = 0;
};

}  // namespace sabci::protocol
