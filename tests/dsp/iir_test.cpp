// Butterworth/notch design, streaming and zero-phase filtering against SciPy's responses
// (tests/data/dsp/scipy_filters.json, made by make_fixtures.py in the same folder).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "sabci/dsp/iir.hpp"

using namespace sabci::dsp;
using nlohmann::json;

namespace {
const json& fixtures() {
  static const json j = [] {
    std::ifstream in(std::string(SABCI_TEST_DATA) + "/dsp/scipy_filters.json");
    return json::parse(in);
  }();
  return j;
}
FilterType typeOf(const std::string& t) {
  return t == "lowpass" ? FilterType::kLowPass : t == "highpass" ? FilterType::kHighPass
         : t == "bandpass" ? FilterType::kBandPass : FilterType::kBandStop;
}
Sos design(const json& d) {
  const auto f = d["f"].get<std::vector<double>>();
  return butterworth(d["order"], typeOf(d["type"]), d["fs"], f[0], f.size() > 1 ? f[1] : 0.0);
}
// samples x channels normal values, sample-major, drawn in that order
std::vector<double> randomFrames(std::size_t samples, std::size_t channels, unsigned seed, double sd) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, sd);
  std::vector<double> x(samples * channels);
  for (auto& v : x) v = n(rng);
  return x;
}
// Channel c of sample-major frames.
std::vector<double> channelOf(const std::vector<double>& frames, std::size_t channels, std::size_t c) {
  std::vector<double> one(frames.size() / channels);
  for (std::size_t s = 0; s < one.size(); ++s) one[s] = frames[s * channels + c];
  return one;
}
double maxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}
}  // namespace

TEST(Butterworth, MatchesScipyCoefficientsAndResponses) {
  for (const json& d : fixtures()["designs"]) {
    const std::string name = d["name"];
    const Sos sos = design(d);
    std::vector<double> b, a;
    transferFunction(sos, b, a);
    const auto rb = d["b"].get<std::vector<double>>(), ra = d["a"].get<std::vector<double>>();
    ASSERT_EQ(b.size(), rb.size()) << name;
    double bscale = 0;
    for (double v : rb) bscale = std::max(bscale, std::abs(v));
    EXPECT_LT(maxAbsDiff(b, rb), 1e-9 * bscale) << name;
    EXPECT_LT(maxAbsDiff(a, ra), 1e-8) << name;
    std::vector<double> imp(d["impulse"].size(), 0.0), step(d["step"].size(), 1.0);
    imp[0] = 1.0;
    EXPECT_LT(maxAbsDiff(filter(sos, imp), d["impulse"].get<std::vector<double>>()), 1e-10) << name;
    EXPECT_LT(maxAbsDiff(filter(sos, step), d["step"].get<std::vector<double>>()), 1e-9) << name;
    if (d.contains("filtfilt_probe")) {
      const auto probe = fixtures()["probe"].get<std::vector<double>>();
      EXPECT_LT(maxAbsDiff(filtfilt(sos, probe), d["filtfilt_probe"].get<std::vector<double>>()), 1e-8) << name;
    }
  }
}

TEST(Notch, MatchesScipyIirnotch) {
  const json& n = fixtures()["notch60_q30_fs1000"];
  const Sos sos = notch(1000.0, 60.0, 30.0);
  std::vector<double> b, a;
  transferFunction(sos, b, a);
  EXPECT_LT(maxAbsDiff(b, n["b"].get<std::vector<double>>()), 1e-12);
  EXPECT_LT(maxAbsDiff(a, n["a"].get<std::vector<double>>()), 1e-12);
  EXPECT_LT(magnitude(sos, 1000.0, 60.0), 1e-9);
  EXPECT_NEAR(magnitude(sos, 1000.0, 10.0), 1.0, 1e-3);
}

TEST(Butterworth, HalfPowerAtTheEdgesAndBadEdgesRefused) {
  const Sos bp = butterworth(4, FilterType::kBandPass, 1000.0, 8.0, 12.0);
  EXPECT_NEAR(magnitude(bp, 1000.0, 8.0), std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(magnitude(bp, 1000.0, 12.0), std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(magnitude(bp, 1000.0, std::sqrt(96.0)), 1.0, 1e-6);
  EXPECT_THROW(butterworth(4, FilterType::kLowPass, 100.0, 60.0), std::invalid_argument);
  EXPECT_THROW(butterworth(4, FilterType::kBandPass, 100.0, 20.0, 10.0), std::invalid_argument);
  const Sos chain = acquisitionChain(1000.0);
  EXPECT_LT(magnitude(chain, 1000.0, 60.0), 1e-6);  // the paper's 60 Hz notch
  EXPECT_NEAR(magnitude(chain, 1000.0, 20.0), 1.0, 0.01);
}

TEST(SosFilter, StreamingEqualsOneShotAcrossChunksAndChannels) {
  const Sos sos = acquisitionChain(1000.0);
  const std::size_t ch = 3, len = 5000;
  const std::vector<double> x = randomFrames(len, ch, 1, 1.0);
  std::vector<double> whole = x;
  SosFilter a(sos, ch);
  a.process(whole.data(), len);
  std::vector<double> chunked = x;
  SosFilter b(sos, ch);
  const std::size_t sizes[] = {1, 7, 100, 1000, 33};
  for (std::size_t at = 0, k = 0; at < len; ++k) {
    const std::size_t size = std::min(sizes[k % 5], len - at);
    b.process(chunked.data() + at * ch, size);
    at += size;
  }
  EXPECT_EQ(whole, chunked);
  for (std::size_t c = 0; c < ch; ++c) {  // and each channel equals its own one-shot filtering
    const auto y = filter(sos, channelOf(x, ch, c));
    for (std::size_t s = 0; s < len; s += 97) EXPECT_DOUBLE_EQ(y[s], whole[s * ch + c]);
  }
}

// The zero-phase filter of many channels at once (what the decoding pipelines run on an epoch) is
// each channel's scipy-checked filtfilt — a few channels (filtered sample by sample), many (one
// section at a time) and a bank of different filters alike — and refuses a signal shorter than
// its padding.
TEST(FiltFilt, ManyChannelsAtOnceAreEachChannelAlone) {
  const Sos sos = butterworth(4, FilterType::kBandPass, 160.0, 8.0, 30.0);
  const std::size_t samples = 800;
  for (const std::size_t channels : {5u, 9u}) {
    SCOPED_TRACE(channels);
    const std::vector<double> data = randomFrames(samples, channels, 3, 10.0);
    std::vector<double> together = data;
    filtfilt(sos, together.data(), samples, channels);
    for (std::size_t c = 0; c < channels; ++c) {
      const std::vector<double> alone = filtfilt(sos, channelOf(data, channels, c));
      for (std::size_t s = 0; s < samples; ++s) ASSERT_EQ(together[s * channels + c], alone[s]) << c << " " << s;
    }
    // from sample 300 on only: the same samples there, the others untouched
    std::vector<double> part = data;
    filtfilt(sos, part.data(), samples, channels, 300);
    for (std::size_t i = 0; i < data.size(); ++i) ASSERT_EQ(part[i], i < 300 * channels ? data[i] : together[i]) << i;
    std::vector<double> short_signal(27 * channels, 1.0);
    EXPECT_THROW(filtfilt(sos, short_signal.data(), 27, channels), std::invalid_argument);
  }
  EXPECT_EQ(filtfiltPadding(sos), 27u);  // scipy: 3 (2 x 4 sections + 1)
  // a bank: each channel through its own band, as that band alone
  std::vector<Sos> bank;
  for (int k = 0; k < 6; ++k) bank.push_back(butterworth(4, FilterType::kBandPass, 160.0, 4.0 + 4 * k, 8.0 + 4 * k));
  const std::vector<double> data = randomFrames(samples, bank.size(), 4, 10.0);
  std::vector<double> together = data;
  filtfilt(bank, together.data(), samples);
  for (std::size_t c = 0; c < bank.size(); ++c) {
    const std::vector<double> alone = filtfilt(bank[c], channelOf(data, bank.size(), c));
    for (std::size_t s = 0; s < samples; ++s) ASSERT_EQ(together[s * bank.size() + c], alone[s]) << c << " " << s;
  }
}
