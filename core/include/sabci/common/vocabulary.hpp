#pragma once
// The session's vocabulary (paper section 2): the participant's classes, a stimulus' cue, a
// decision, the event types of a run and the kinds of arm command. Typed everywhere inside
// sabci; their names (LHIM, RHIM, REST, IMAGINE, NONE, "stimulus", "move", ...) appear only at
// the edges: files (TSV, protocol YAML, model JSON), LSL markers, the prompt and the UI.
// A leaf (the standard library only): decode, protocol, control, session, analysis and ui share
// it without pulling each other in.
#include <array>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>

namespace sabci {

// Imagined movement of the left hand, of the right hand, or rest (paper section 2.1).
enum class MiClass : std::uint8_t { kLeftHand, kRightHand, kRest };
inline constexpr std::array<MiClass, 3> kMiClasses{MiClass::kLeftHand, MiClass::kRightHand, MiClass::kRest};
std::string_view name(MiClass c);                         // "LHIM", "RHIM", "REST"
std::optional<MiClass> parseMiClass(std::string_view s);  // exactly those names

// Which BCI a protocol drives (paper section 2): process control (the effector ±10 mm along an
// axis), goal selection (pick the disk, place it on the left or right target), or none (training).
enum class Bci : std::uint8_t { kAny, kProcessControl, kGoalSelection };
inline constexpr std::array<Bci, 3> kBcis{Bci::kAny, Bci::kProcessControl, Bci::kGoalSelection};
std::string_view name(Bci b);                     // "any", "process-control", "goal-selection"
std::optional<Bci> parseBci(std::string_view s);  // exactly those names
std::string_view text(Bci b);                     // as people say it: "process control", "goal selection", "training"
// A run's BIDS task label as people say it: "goaluncued" -> "goal selection, uncued",
// "processcued" -> "process control, cued", "training"; any other label as it is.
std::string taskText(std::string_view task);
// The BCI a task label names ("goal..." goal selection, "process..." process control), else kAny.
Bci taskBci(std::string_view task);

// The process-control BCI's axes (paper section 3.4): the effector moves along one at a time.
enum class Axis : std::uint8_t { kX, kY, kZ };
std::string_view name(Axis a);                      // "x", "y", "z"
std::optional<Axis> parseAxis(std::string_view s);  // exactly those names

// What a stimulus shows (paper section 3.1): one class's cue (left arrow, right arrow, black
// screen) or, uncued, "Imagine": the participant chooses (IMAGINE).
struct Cue {
  constexpr Cue() = default;                   // IMAGINE
  constexpr Cue(MiClass c) : cls(c) {}         // NOLINT(google-explicit-constructor): a class's cue
  std::optional<MiClass> cls;
  bool cued() const { return cls.has_value(); }
  friend bool operator==(const Cue&, const Cue&) = default;
  friend bool operator==(const Cue& c, MiClass m) { return c.cls == m; }
};
std::string_view name(const Cue& c);  // a class's name or "IMAGINE"
std::optional<Cue> parseCue(std::string_view s);

// A stimulus' classification (paper section 2.4): a class, or none when the three pairwise
// votes have no 2-of-3 winner or the epoch's samples did not arrive.
struct Decision {
  constexpr Decision() = default;              // NONE
  constexpr Decision(MiClass c) : cls(c) {}    // NOLINT(google-explicit-constructor): a class decided
  std::optional<MiClass> cls;
  bool none() const { return !cls; }
  friend bool operator==(const Decision&, const Decision&) = default;
  friend bool operator==(const Decision& d, MiClass m) { return d.cls == m; }
};
std::string_view name(const Decision& d);  // a class's name or "NONE"
std::optional<Decision> parseDecision(std::string_view s);

// One pairwise classifier's vote over a stimulus' sub-epochs (paper section 2.4: three pairwise
// LDAs, 2-of-3 vote): the pair's classes, the sub-epochs that chose the second, and the winner.
struct PairVotes {
  MiClass a{}, b{};
  int votes_b = 0, sub_epochs = 0;
  MiClass winner{};
  friend bool operator==(const PairVotes&, const PairVotes&) = default;
};

// The entries of a run's event log (`_events.tsv` trial_type, CLI.md).
enum class EventType : std::uint8_t {
  kBaseline,
  kCross,
  kBeep,
  kStimulus,
  kDecision,
  kIntent,
  kAction,
  kPause,
  kResume,
  kAbort,
  kDeviceFault,
  kDeviceRecovered,
  kEegGap,  // samples the EEG stream lacked, recorded as zeros (the duration says how long)
};
std::string_view name(EventType t);  // "baseline", ..., "device_fault", "device_recovered", "eeg_gap"
std::optional<EventType> parseEventType(std::string_view s);
// What the participant's screen shows at its onset (the displayed onset is measured for these).
bool shownOnScreen(EventType t);

// What the arm sent (the robot log's `command` column).
enum class ArmCommandKind : std::uint8_t {
  kMove,
  kGripperClose,
  kGripperOpen,
  kTorqueOn,
  kTorqueOff,
  kHold,  // the fail-safe held every servo after a bus or servo error
  kEmergencyStop,
};
std::string_view name(ArmCommandKind k);  // "move", "gripper close", ..., "hold (fault)", "emergency stop"

// For messages and test output.
std::ostream& operator<<(std::ostream& os, MiClass c);
std::ostream& operator<<(std::ostream& os, const Cue& c);
std::ostream& operator<<(std::ostream& os, const Decision& d);
std::ostream& operator<<(std::ostream& os, EventType t);
std::ostream& operator<<(std::ostream& os, ArmCommandKind k);

}  // namespace sabci
