#include "sabci/protocol/session_ports.hpp"

#include <cmath>
#include <sstream>

namespace sabci::protocol {

std::string text(const ActionTask& t) {
  auto axis = [](const std::optional<Axis>& a) { return a ? std::string(name(*a)) : std::string("?"); };
  switch (t.kind) {
    case ActionKind::kNone:
      return "none";
    case ActionKind::kHome:
      return "home";
    case ActionKind::kStep: {
      std::ostringstream s;
      s << "step " << axis(t.axis) << (t.step_mm >= 0 ? "+" : "-") << std::abs(t.step_mm);
      return s.str();
    }
    case ActionKind::kStepRefused:
      return "step refused";
    case ActionKind::kHold:
      return "hold";
    case ActionKind::kHoldNoDecision:
      return "hold (no decision)";
    case ActionKind::kAxisChange:
      return "axis " + axis(t.axis) + "->" + axis(t.to_axis);
    case ActionKind::kStayHome:
      return "stay home";
    case ActionKind::kPickPlace:
      return std::string("pick-place ") + (t.side == Side::kRight ? "right" : "left") +
             (t.target_colour.empty() ? "" : " (" + t.target_colour + ")");
  }
  return "?";
}

}  // namespace sabci::protocol
