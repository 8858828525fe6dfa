// Signal quality against values worked out by hand: a sinusoid of amplitude A has RMS A/√2,
// and over whole periods sinusoids of different frequencies are orthogonal.
#include "sabci/eeg/signal_quality.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace sabci::eeg {
namespace {

std::vector<float> twoChannels(double alpha_uv, double line_uv, double fs = 1000, int n = 1000) {
  std::vector<float> x(2 * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = i / fs;
    x[2 * i] = static_cast<float>(5.0 + alpha_uv * std::sin(2 * std::numbers::pi * 10 * t) +
                                  line_uv * std::sin(2 * std::numbers::pi * 60 * t + 0.3));
    x[2 * i + 1] = 3.0f;  // flat
  }
  return x;
}

TEST(SignalQuality, RmsAndLineNoiseOfKnownSinusoids) {
  const auto x = twoChannels(20, 10);
  const ChannelQuality q = channelQuality(x.data(), 1000, 2, 1000, 60);
  EXPECT_NEAR(q.rms_uv, std::sqrt(20 * 20 / 2.0 + 10 * 10 / 2.0), 1e-3);  // 15.811 (the offset removed)
  EXPECT_NEAR(q.line_uv, 10 / std::sqrt(2.0), 1e-3);                      // 7.071: only the 60 Hz part
  EXPECT_EQ(q.quality, Quality::kFair);                                   // above the 5 uV line limit
  EXPECT_NE(q.reason.find("line noise"), std::string::npos);
}

TEST(SignalQuality, CleanChannelIsGoodAndFiftyHertzMainsIsMeasuredThere) {
  const auto x = twoChannels(20, 0);
  EXPECT_EQ(channelQuality(x.data(), 1000, 2, 1000, 60).quality, Quality::kGood);
  EXPECT_NEAR(channelQuality(x.data(), 1000, 2, 1000, 60).line_uv, 0.0, 1e-3);
  EXPECT_NEAR(channelQuality(x.data(), 1000, 2, 1000, 50).line_uv, 0.0, 1e-3);
}

TEST(SignalQuality, FlatChannelAndHugeDriftAreBad) {
  const auto x = twoChannels(20, 0);
  const ChannelQuality flat = channelQuality(x.data() + 1, 1000, 2, 1000);
  EXPECT_EQ(flat.quality, Quality::kBad);
  EXPECT_EQ(flat.reason, "flat");
  const auto big = twoChannels(300, 0);
  const ChannelQuality drift = channelQuality(big.data(), 1000, 2, 1000);
  EXPECT_EQ(drift.quality, Quality::kBad);
  EXPECT_NEAR(drift.rms_uv, 300 / std::sqrt(2.0), 1e-2);
  EXPECT_EQ(channelQuality(x.data(), 0, 2, 1000).quality, Quality::kBad);
}

}  // namespace
}  // namespace sabci::eeg
