// The 1.00 feed's Boost portable archive (what an old outlet sends).
#include "fuzz_target.hpp"
#include "sabci/lsl/portable_archive.hpp"

SABCI_FUZZ_TARGET(lsl_archive) {
  using namespace sabci::lsl;
  if (size < 1) return 0;
  const auto format = static_cast<ChannelFormat>(1 + data[0] % 7);
  archive::Reader r(std::span<const std::uint8_t>(data + 1, size - 1));
  if (!r.header()) return 0;
  std::string info;
  if (!r.string(info)) return 0;
  Sample s;
  for (int k = 0; k < 1000 && r.sample(format, 4, s, k == 0); ++k) {
  }
  if (r.used() > size - 1) __builtin_trap();
  return 0;
}
