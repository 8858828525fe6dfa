#include "sabci/common/vocabulary.hpp"

#include <ostream>

namespace sabci {
namespace {

constexpr std::array<std::string_view, 13> kEventNames{
    "baseline", "cross",  "beep",  "stimulus",     "decision",         "intent", "action",
    "pause",    "resume", "abort", "device_fault", "device_recovered", "eeg_gap"};

}  // namespace

std::string_view name(MiClass c) {
  switch (c) {
    case MiClass::kLeftHand:
      return "LHIM";
    case MiClass::kRightHand:
      return "RHIM";
    case MiClass::kRest:
      return "REST";
  }
  return "?";
}

std::string_view name(Bci b) {
  switch (b) {
    case Bci::kAny:
      return "any";
    case Bci::kProcessControl:
      return "process-control";
    case Bci::kGoalSelection:
      return "goal-selection";
  }
  return "?";
}

std::string_view text(Bci b) {
  switch (b) {
    case Bci::kAny:
      return "training";
    case Bci::kProcessControl:
      return "process control";
    case Bci::kGoalSelection:
      return "goal selection";
  }
  return "?";
}

Bci taskBci(std::string_view task) {
  if (task.starts_with("goal")) return Bci::kGoalSelection;
  if (task.starts_with("process")) return Bci::kProcessControl;
  return Bci::kAny;
}

std::string taskText(std::string_view task) {
  const Bci b = taskBci(task);
  if (b == Bci::kAny) return std::string(task);
  const std::string_view rest = task.substr(b == Bci::kGoalSelection ? 4 : 7);
  if (rest != "cued" && rest != "uncued") return std::string(task);
  return std::string(text(b)) + ", " + std::string(rest);
}

std::string_view name(Axis a) {
  switch (a) {
    case Axis::kX:
      return "x";
    case Axis::kY:
      return "y";
    case Axis::kZ:
      return "z";
  }
  return "?";
}

std::optional<Axis> parseAxis(std::string_view s) {
  for (Axis a : {Axis::kX, Axis::kY, Axis::kZ})
    if (name(a) == s) return a;
  return std::nullopt;
}

std::optional<Bci> parseBci(std::string_view s) {
  for (Bci b : kBcis)
    if (name(b) == s) return b;
  return std::nullopt;
}

std::optional<MiClass> parseMiClass(std::string_view s) {
  for (MiClass c : kMiClasses)
    if (name(c) == s) return c;
  return std::nullopt;
}

std::string_view name(const Cue& c) { return c.cls ? name(*c.cls) : "IMAGINE"; }

std::optional<Cue> parseCue(std::string_view s) {
  if (s == "IMAGINE") return Cue{};
  if (auto c = parseMiClass(s)) return Cue{*c};
  return std::nullopt;
}

std::string_view name(const Decision& d) { return d.cls ? name(*d.cls) : "NONE"; }

std::optional<Decision> parseDecision(std::string_view s) {
  if (s == "NONE") return Decision{};
  if (auto c = parseMiClass(s)) return Decision{*c};
  return std::nullopt;
}

std::string_view name(EventType t) {
  const auto i = static_cast<std::size_t>(t);
  return i < kEventNames.size() ? kEventNames[i] : "?";
}

std::optional<EventType> parseEventType(std::string_view s) {
  for (std::size_t i = 0; i < kEventNames.size(); ++i)
    if (kEventNames[i] == s) return static_cast<EventType>(i);
  return std::nullopt;
}

bool shownOnScreen(EventType t) { return t == EventType::kBaseline || t == EventType::kCross || t == EventType::kStimulus; }

std::string_view name(ArmCommandKind k) {
  switch (k) {
    case ArmCommandKind::kMove:
      return "move";
    case ArmCommandKind::kGripperClose:
      return "gripper close";
    case ArmCommandKind::kGripperOpen:
      return "gripper open";
    case ArmCommandKind::kTorqueOn:
      return "torque on";
    case ArmCommandKind::kTorqueOff:
      return "torque off";
    case ArmCommandKind::kHold:
      return "hold (fault)";
    case ArmCommandKind::kEmergencyStop:
      return "emergency stop";
  }
  return "?";
}

std::ostream& operator<<(std::ostream& os, MiClass c) { return os << name(c); }
std::ostream& operator<<(std::ostream& os, const Cue& c) { return os << name(c); }
std::ostream& operator<<(std::ostream& os, const Decision& d) { return os << name(d); }
std::ostream& operator<<(std::ostream& os, EventType t) { return os << name(t); }
std::ostream& operator<<(std::ostream& os, ArmCommandKind k) { return os << name(k); }

}  // namespace sabci
