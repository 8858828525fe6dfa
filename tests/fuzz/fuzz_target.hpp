#pragma once
// One harness source serves two builds. In the fuzz preset (SABCI_FUZZ_MAIN) it is a libFuzzer
// target; in every other build the same function is registered by name, and
// regressions_test.cpp replays the seed corpus and every crash input kept in regressions/
// through it, so a fixed crash stays fixed under GCC, ASan and Release alike.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

namespace sabci::fuzz {

using Target = int (*)(const std::uint8_t*, std::size_t);
std::map<std::string, Target>& registry();
struct Register {
  Register(const char* name, Target t) { registry()[name] = t; }
};
inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace sabci::fuzz

#ifdef SABCI_FUZZ_MAIN
#define SABCI_FUZZ_TARGET(name)                                                                   \
  static int name##_target(const std::uint8_t* data, std::size_t size);                           \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {             \
    return name##_target(data, size);                                                             \
  }                                                                                               \
  static int name##_target(const std::uint8_t* data, std::size_t size)
#else
#define SABCI_FUZZ_TARGET(name)                                                                   \
  static int name##_target(const std::uint8_t* data, std::size_t size);                           \
  static const ::sabci::fuzz::Register name##_registered(#name, name##_target);                   \
  static int name##_target(const std::uint8_t* data, std::size_t size)
#endif
