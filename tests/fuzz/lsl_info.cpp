// A stream header from any host that answers a query (shortinfo) or a fullinfo request.
#include <string>

#include "fuzz_target.hpp"
#include "sabci/lsl/stream_info.hpp"

SABCI_FUZZ_TARGET(lsl_info) {
  using namespace sabci::lsl;
  const std::string xml(sabci::fuzz::text(data, size));
  auto info = parseXml(xml);
  if (info) {
    if (info->channel_count < 0 || info->channel_count > 4096) __builtin_trap();
    if (info->channel_labels.size() > static_cast<std::size_t>(info->channel_count)) __builtin_trap();
    (void)parseXml(toXml(*info, true));
    (void)matchesQuery(*info, "name='" + info->name + "' and type='EEG'");
  }
  return 0;
}
