// Both sides of the feed handshake: a consumer's request (the outlet parses it) and an outlet's
// reply (the inlet parses it).
#include <string>

#include "fuzz_target.hpp"
#include "sabci/lsl/feed_handshake.hpp"

SABCI_FUZZ_TARGET(lsl_handshake) {
  using namespace sabci::lsl;
  const std::string head(sabci::fuzz::text(data, size));
  if (auto r = parseFeedRequest(head); r) {
    if (r->value_size > 64 || r->byte_order > 9999 || r->uid.size() > 1024) __builtin_trap();
  }
  if (auto r = parseFeedReply(head); r) {
    if (r->byte_order != 1234 && r->byte_order != 4321) __builtin_trap();
  }
  return 0;
}
