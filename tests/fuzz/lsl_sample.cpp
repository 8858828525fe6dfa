// A peer's sample bytes (the 1.10 feed): the first byte chooses format, channel count and byte
// order; the rest is decoded sample after sample, as the inlet's reader thread does.
#include <span>

#include "fuzz_target.hpp"
#include "sabci/lsl/sample_codec.hpp"

SABCI_FUZZ_TARGET(lsl_sample) {
  using namespace sabci::lsl;
  if (size < 2) return 0;
  const auto format = static_cast<ChannelFormat>(1 + data[0] % 7);
  const std::size_t channels = 1 + data[1] % 64;
  const bool reverse = data[0] & 0x80;
  std::span<const std::uint8_t> in(data + 2, size - 2);
  Sample s;
  for (int k = 0; k < 1000 && !in.empty(); ++k) {
    auto used = decodeSample(format, channels, in, s, reverse);
    if (!used || *used == 0) break;
    if (*used > in.size()) __builtin_trap();  // never claims bytes it was not given
    std::vector<std::uint8_t> again;
    encodeSample(format, channels, s, again, reverse);
    in = in.subspan(*used);
  }
  return 0;
}
