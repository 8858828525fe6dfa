// Signal quality against values worked out by hand: a sinusoid of amplitude A has RMS A/√2,
// and over whole periods sinusoids of different frequencies are orthogonal.
#include "sabci/eeg/signal_quality.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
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

// The montage's go/no-go (issue 31): eleven EEG channels of 10 µV noise, one of them flat, one railing (an
// amplifier clipped at +100 µV), one at 4.5x the montage's RMS, and an HEOG whose 80 µV gaze steps
// would be "bad" RMS for an EEG channel but are the eyes'. The no-go names the flat and railing
// channels; the loud one is fair; the HEOG is good; without the two bad ones it is a go.
TEST(SignalQuality, TheMontagesGoNoGoNamesEachChannelAndJudgesEogAsEog) {
  const std::vector<std::string> labels{"Fp1", "Fp2", "F3", "F4", "C3", "C4", "P3", "P4", "O1", "O2", "Cz", "HEOG"};
  const std::size_t nc = labels.size(), n = 2000;
  const double fs = 500;
  std::vector<float> x(nc * n);
  std::uint64_t seed = 12345;
  auto noise = [&seed] {  // a uniform(-1,1) sum of 4: near normal, SD 1.15
    double s = 0;
    for (int k = 0; k < 4; ++k) {
      seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
      s += static_cast<double>(seed >> 11) / 9007199254740992.0 * 2 - 1;
    }
    return s;
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < nc; ++c) {
      double v = 9 * noise();
      if (c == 2) v = 4.0;                                          // F3: flat
      if (c == 5) v = std::min(100.0, 60 * noise());                // C4: railing at +100
      if (c == 8) v *= 4.5;                                         // O1: 4.5x the montage
      if (c == 11) v = (i / 400) % 2 ? 80.0 + noise() : -80.0 + noise();  // HEOG: gaze steps
      x[i * nc + c] = static_cast<float>(v);
    }
  const QualityCheck q = checkChannels(labels, x.data(), n, fs, 60);
  ASSERT_EQ(q.channels.size(), nc);
  EXPECT_FALSE(q.go);
  EXPECT_EQ(q.channels[2].quality, Quality::kBad);
  EXPECT_EQ(q.channels[2].reason, "flat");
  EXPECT_EQ(q.channels[5].quality, Quality::kBad);
  EXPECT_EQ(q.channels[5].reason, "railing");
  EXPECT_EQ(q.channels[8].quality, Quality::kFair);
  EXPECT_NE(q.channels[8].reason.find("the montage's"), std::string::npos) << q.channels[8].reason;
  EXPECT_EQ(q.channels[11].quality, Quality::kGood) << q.channels[11].reason;
  EXPECT_EQ(q.channels[0].quality, Quality::kGood) << q.channels[0].reason;
  EXPECT_NE(q.summary.find("no go: F3 flat, C4 railing"), std::string::npos) << q.summary;
  EXPECT_NE(q.summary.find("fair: O1 RMS"), std::string::npos) << q.summary;
  // the flat and railing electrodes fixed: a go, the loud one still listed as fair
  for (std::size_t i = 0; i < n; ++i) {
    x[i * nc + 2] = static_cast<float>(9 * noise());
    x[i * nc + 5] = static_cast<float>(9 * noise());
  }
  const QualityCheck fixed = checkChannels(labels, x.data(), n, fs, 60);
  EXPECT_TRUE(fixed.go) << fixed.summary;
  EXPECT_EQ(fixed.summary.rfind("go; fair: O1", 0), 0u) << fixed.summary;
  // the same HEOG named as an EEG site is not good: its size is judged only when it is EEG
  auto as_eeg = labels;
  as_eeg[11] = "T3";
  EXPECT_NE(checkChannels(as_eeg, x.data(), n, fs, 60).channels[11].quality, Quality::kGood);
}
}  // namespace sabci::eeg
