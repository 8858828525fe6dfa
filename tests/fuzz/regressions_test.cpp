// Every seed and every input that once crashed a harness (tests/fuzz/regressions/<harness>/),
// replayed through the harness in the ordinary test binary: under GCC, Release and ASan alike.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_target.hpp"

namespace sabci::fuzz {
std::map<std::string, Target>& registry() {
  static std::map<std::string, Target> r;
  return r;
}
}  // namespace sabci::fuzz

namespace fs = std::filesystem;

TEST(FuzzRegressions, EveryHarnessIsRegistered) {
  for (const char* name : {"lsl_sample", "lsl_info", "lsl_query", "lsl_handshake", "lsl_archive", "lsl_config",
                           "dynamixel_status", "protocol_yaml", "rig_yaml", "model_json", "bci2000", "bdf_repair",
                           "locate", "xdf"})
    EXPECT_TRUE(sabci::fuzz::registry().count(name)) << name;
}

TEST(FuzzRegressions, SeedsAndFoundCrashesRunClean) {
  const fs::path root = fs::path(SABCI_TEST_DATA).parent_path() / "fuzz";
  std::size_t replayed = 0;
  for (const auto& [name, target] : sabci::fuzz::registry()) {
    for (const char* kind : {"corpus", "regressions"}) {
      const fs::path dir = root / kind / name;
      if (!fs::is_directory(dir)) continue;
      for (const auto& e : fs::directory_iterator(dir)) {
        if (!e.is_regular_file()) continue;
        std::ifstream in(e.path(), std::ios::binary);
        const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        SCOPED_TRACE(e.path().string());
        EXPECT_EQ(target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
        ++replayed;
      }
    }
  }
  EXPECT_GE(replayed, 14u);  // at least a seed per harness
}
