#pragma once
// Session values in tests, written as the log writes them ("stimulus", "RHIM"): parsed through
// the vocabulary's own names, so a misspelt one fails the test instead of meaning something else.
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "sabci/common/vocabulary.hpp"
#include "sabci/protocol/session_ports.hpp"

namespace sabci::test {

inline EventType eventType(std::string_view s) {
  const auto t = parseEventType(s);
  EXPECT_TRUE(t.has_value()) << "no event type " << s;
  return t.value_or(EventType::kAbort);
}

inline MiClass miClass(std::string_view s) {
  const auto c = parseMiClass(s);
  EXPECT_TRUE(c.has_value()) << "no class " << s;
  return c.value_or(MiClass::kRest);
}

// An event of the log; a stimulus' value is its cue.
inline protocol::SessionEvent event(std::int64_t id, double onset_s, double duration_s, std::string_view type,
                                    std::string value = "", int trial = 0) {
  protocol::SessionEvent e{id, onset_s, duration_s, eventType(type), value, trial, {}};
  if (e.type == EventType::kStimulus) {
    const auto cue = parseCue(value);
    EXPECT_TRUE(cue.has_value()) << "no cue " << value;
    e.cue = cue.value_or(Cue{});
  }
  return e;
}

}  // namespace sabci::test
