// A resolver's query, as an outlet receives it in a datagram.
#include <string>

#include "fuzz_target.hpp"
#include "sabci/lsl/stream_info.hpp"

SABCI_FUZZ_TARGET(lsl_query) {
  using namespace sabci::lsl;
  static const StreamInfo info = [] {
    StreamInfo i;
    i.name = "sabci-eeg";
    i.type = "EEG";
    i.channel_count = 19;
    i.source_id = "sabci-eeg";
    i.uid = "0123";
    return i;
  }();
  (void)matchesQuery(info, std::string(sabci::fuzz::text(data, size)));
  return 0;
}
