#pragma once
// A `paper` model of the shape the paper's online decoder runs (three pairwise LDAs, four
// Laplacian band powers each, 2 s sub-epochs every 62.5 ms), for the benchmarks.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sabci/decode/classifier.hpp"

namespace sabci::bench {

// On `channels` (which must hold C3, C4, P3, Cz) at 1000 Hz, the 0.5-3.5 s window after the cue.
inline nlohmann::json paperModel(const std::vector<std::string>& channels) {
  const char* classes[3] = {"LHIM", "REST", "RHIM"};
  const char* chans[4] = {"C3", "C4", "P3", "Cz"};
  nlohmann::json pairs = nlohmann::json::array();
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      nlohmann::json f = nlohmann::json::array();
      for (int k = 0; k < 4; ++k) f.push_back({{"channel", chans[k]}, {"band_hz", {9.0 + 2 * k, 13.0 + 2 * k}}});
      pairs.push_back({{"classes", {classes[a], classes[b]}},
                       {"features", f},
                       {"sub_epochs", {{"length_s", 2.0}, {"step_s", 0.0625}, {"anchor", "ending"}}},
                       {"lda", {{"w", {1.0, -1.0, 0.5, -0.5}}, {"b", 0.1}}}});
    }
  return {{"model_version", decode::kModelVersion}, {"pipeline", "paper"}, {"classes", {"LHIM", "REST", "RHIM"}},
          {"channels", channels}, {"sampling_rate_hz", 1000.0}, {"window_s", {0.5, 3.5}}, {"margin_s", 2.0}, {"margin_after_s", 0.0},
          {"pairs", pairs}};
}

}  // namespace sabci::bench
