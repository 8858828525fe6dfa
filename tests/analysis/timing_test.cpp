// The timing sensors' onsets (analysis/timing.hpp) on signals of known onsets.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "sabci/analysis/timing.hpp"

using namespace sabci;
using namespace sabci::analysis;

namespace {
constexpr double kFs = 1000;
// a photodiode: dark 0, lit `level` for 50 ms from each onset, noise of SD 5; 2 channels interleaved
std::vector<float> photodiode(const std::vector<double>& onsets, double level, double seconds, int other_channel_value = 7) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 5);
  const auto n = static_cast<std::size_t>(seconds * kFs);
  std::vector<float> x(2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / kFs;
    bool lit = false;
    for (double o : onsets) lit = lit || (t >= o && t < o + 0.05);
    x[2 * k] = static_cast<float>(other_channel_value);
    x[2 * k + 1] = static_cast<float>((lit ? level : 0.0) + noise(rng));
  }
  return x;
}
}  // namespace

TEST(Timing, FindsEachLightOnsetToASampleAndPairsIt) {
  std::vector<double> onsets;
  for (int k = 0; k < 20; ++k) onsets.push_back(1.0 + 2.0 * k + 0.00037 * k);  // between samples
  const auto x = photodiode(onsets, 2000, 42);
  auto d = detectOnsets(x.data() + 1, x.size() / 2, 2, kFs, 1, SensorSignal::kLevel);
  ASSERT_TRUE(d.ok()) << d.error().message;
  ASSERT_EQ(d->onsets_s.size(), onsets.size());
  for (std::size_t k = 0; k < onsets.size(); ++k) EXPECT_NEAR(d->onsets_s[k], onsets[k], 1.0 / kFs) << k;
  // events 30 ms before each light: lag 30 ms; an event without light is missed
  std::vector<TimedEvent> ev;
  for (double o : onsets) ev.push_back({o - 0.030, std::nan("")});
  ev.push_back({41.0, std::nan("")});
  const EventTiming t = pairOnsets(ev, d->onsets_s);
  EXPECT_EQ(t.lag.n, 20);
  EXPECT_EQ(t.missed, 1);
  EXPECT_EQ(t.extra, 0);
  EXPECT_NEAR(t.lag.mean, 30.0, 0.5);
  EXPECT_LT(t.lag.sd, 0.6);
  EXPECT_FALSE(t.from_displayed);
  // with displayed onsets 20 ms after the software onsets: the lag is from them
  for (auto& e : ev) e.displayed_s = e.onset_s + 0.020;
  const EventTiming shown = pairOnsets(ev, d->onsets_s);
  EXPECT_TRUE(shown.from_displayed);
  EXPECT_NEAR(shown.lag.mean, 10.0, 0.5);
  EXPECT_NEAR(shown.onset_lag.mean, 30.0, 0.5);
  // a light nobody asked for is extra
  const EventTiming fewer = pairOnsets({ev.begin(), ev.begin() + 10}, d->onsets_s);
  EXPECT_EQ(fewer.extra, 10);
}

TEST(Timing, ANegativePolarityAndAToneAreFoundToo) {
  const std::vector<double> onsets{1.0, 3.5, 6.25};
  auto inverted = photodiode(onsets, -1500, 8);
  auto d = detectOnsets(inverted.data() + 1, inverted.size() / 2, 2, kFs, -1, SensorSignal::kLevel);
  ASSERT_TRUE(d.ok()) << d.error().message;
  ASSERT_EQ(d->onsets_s.size(), 3u);
  // a 220 Hz tone of 100 ms: one onset each (the hold bridges its zero crossings)
  std::vector<float> tone(8000);
  for (std::size_t k = 0; k < tone.size(); ++k) {
    const double t = static_cast<double>(k) / kFs;
    for (double o : onsets)
      if (t >= o && t < o + 0.1) tone[k] = static_cast<float>(800 * std::sin(2 * std::numbers::pi * 220 * (t - o)));
  }
  DetectOptions o;
  o.on_fraction = 0.3;
  o.off_fraction = 0.15;
  auto a = detectOnsets(tone.data(), tone.size(), 1, kFs, 1, SensorSignal::kTone, o);
  ASSERT_TRUE(a.ok()) << a.error().message;
  ASSERT_EQ(a->onsets_s.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(a->onsets_s[k], onsets[k], 0.001);
}

TEST(Timing, AChannelWithoutTwoLevelsIsRefused) {
  const auto x = photodiode({}, 2000, 10);  // noise only
  auto d = detectOnsets(x.data() + 1, x.size() / 2, 2, kFs, 1, SensorSignal::kLevel);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().message.find("one level, not two"), std::string::npos) << d.error().message;
  // the wrong polarity: the lit level is below rest, so there is no second level above it
  const auto lit = photodiode({1.0, 3.0, 5.0}, 2000, 8);
  EXPECT_FALSE(detectOnsets(lit.data() + 1, lit.size() / 2, 2, kFs, -1, SensorSignal::kLevel).ok());
  // a constant channel (the other one): refused, not divided by zero
  EXPECT_FALSE(detectOnsets(lit.data(), lit.size() / 2, 2, kFs, 1, SensorSignal::kLevel).ok());
}

TEST(Timing, ARecordingThatIsNotThereIsAnErrorNotAThrow) {
  for (const char* f : {"/nowhere/sub-x_ses-1_task-t_run-1_eeg.bdf", "/_eeg.bdf", "sub-_eeg.bdf", "/a/b/c/sub-1/ses-1/eeg/x_eeg.bdf"}) {
    Result<RecordingTiming> t = makeError(ErrorCode::kBadInput, "");
    EXPECT_NO_THROW(t = measureRecording(f)) << f;
    EXPECT_FALSE(t.ok()) << f;
    EXPECT_NO_THROW(t = measureRecording(f, TimingSensors{SensorChannel{"AUX1", 1}, std::nullopt})) << f;
    EXPECT_FALSE(t.ok()) << f;
  }
}
