#pragma once
// A run's events and decisions as marker strings, the same on LSL (sabci-markers,
// sabci-decisions) and in the XDF recording: "stimulus:LHIM", "baseline",
// "trial=3 cue=IMAGINE intent=RHIM decision=RHIM".
#include <string>

#include "sabci/protocol/session_ports.hpp"

namespace sabci::session {

inline std::string markerText(const protocol::SessionEvent& e) {
  const std::string type(name(e.type));
  return e.value.empty() ? type : type + ":" + e.value;
}

inline std::string decisionText(const protocol::TrialDecision& d) {
  return "trial=" + std::to_string(d.trial) + " cue=" + std::string(name(d.cue)) +
         " intent=" + std::string(d.intent ? name(*d.intent) : "n/a") + " decision=" + std::string(name(d.decision));
}

}  // namespace sabci::session
