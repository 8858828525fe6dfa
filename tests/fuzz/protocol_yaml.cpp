// A protocol file: refused with file:line: field, or accepted with every value in range.
#include <string>

#include "fuzz_target.hpp"
#include "sabci/common/load_error.hpp"
#include "sabci/protocol/protocol.hpp"

SABCI_FUZZ_TARGET(protocol_yaml) {
  using namespace sabci::protocol;
  try {
    const Protocol p = parseProtocol(std::string(sabci::fuzz::text(data, size)), "fuzz.yaml");
    if (p.stimulusCount() < 1 || p.stimulusCount() > kMaxStimuli || !(p.baseline_s <= kMaxDuration_s)) __builtin_trap();
    (void)stimulusOrder(p, 7);
  } catch (const sabci::LoadError&) {
  }
  return 0;
}
