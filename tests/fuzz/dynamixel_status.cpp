// Bytes from the servo bus (a servo, noise, an echoing adapter) through the Protocol 1.0 parser.
#include <span>

#include "fuzz_target.hpp"
#include "sabci/robot/protocol1.hpp"

SABCI_FUZZ_TARGET(dynamixel_status) {
  sabci::robot::protocol1::PacketParser p;
  // in pieces, as they come off a serial port
  std::size_t at = 0;
  while (at < size) {
    const std::size_t n = std::min<std::size_t>(size - at, 1 + data[at] % 17);
    p.feed(std::span(data + at, n));
    at += n;
    while (auto pkt = p.next())
      if (pkt->params.size() > 253) __builtin_trap();
  }
  return 0;
}
