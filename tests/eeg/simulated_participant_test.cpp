// The simulated participant, measured rather than assumed: ERD depth at C3/C4 by Welch band
// power, the P300 at Pz by epoch averaging, the fatigue trend, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include <filesystem>
#include <fstream>

#include "sabci/common/load_error.hpp"
#include "sabci/dsp/spectrum.hpp"
#include "sabci/eeg/simulated_participant.hpp"
#include "sabci/rig/rig.hpp"

using namespace sabci;
using namespace sabci::eeg;

namespace {
std::size_t channel(const SimulatedParticipant& p, const std::string& label) {
  const auto& l = p.info().labels;
  const auto it = std::find(l.begin(), l.end(), label);
  EXPECT_NE(it, l.end()) << label;
  return static_cast<std::size_t>(it - l.begin());
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}
std::vector<double> trace(const EegChunk& c, std::size_t ch, std::size_t from, std::size_t n) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = c.at(from + i, ch);
  return x;
}

struct ErdMeasurement {
  double c3_rhim, c4_rhim, c3_lhim, c4_lhim;  // relative drop of mu-band power vs REST trials
};

ErdMeasurement measureErd(const ParticipantProfile& prof, std::uint64_t seed, bool online = false) {
  SimulatedParticipant p(prof, rig::paperMontage(), 1000.0, seed);
  p.setOnline(online);
  EXPECT_TRUE(p.start(time::Nanos(0)).ok());
  const int trials = 60;  // 20 of each class, interleaved
  std::vector<Intent> intents;
  constexpr Intent kOrder[3] = {Intent::kRest, Intent::kLeftHand, Intent::kRightHand};
  for (int k = 0; k < trials; ++k) intents.push_back(kOrder[k % 3]);
  for (int k = 0; k < trials; ++k) p.imagine(intents[k], 2.0 + 7.0 * k, 4.0);
  EegChunk c;
  p.generate(static_cast<std::size_t>((2.0 + 7.0 * trials) * 1000), c);
  const std::size_t c3 = channel(p, "C3"), c4 = channel(p, "C4");
  std::vector<double> power[3][2];
  for (int k = 0; k < trials; ++k) {
    const auto start = static_cast<std::size_t>((2.0 + 7.0 * k + 0.5 + 0.3) * 1000);  // ERD fully on
    for (int e = 0; e < 2; ++e) {
      const auto psd = dsp::welch(trace(c, e == 0 ? c3 : c4, start, 3200), 1000.0, 1024);
      power[static_cast<int>(intents[k])][e].push_back(dsp::bandPower(psd, prof.mu_hz - 2, prof.mu_hz + 2));
    }
  }
  // ERD is multiplicative: the ratio of medians is robust to the occasional artefact.
  auto drop = [&](Intent i, int e) { return 1.0 - median(power[static_cast<int>(i)][e]) / median(power[static_cast<int>(Intent::kRest)][e]); };
  return {drop(Intent::kRightHand, 0), drop(Intent::kRightHand, 1), drop(Intent::kLeftHand, 0),
          drop(Intent::kLeftHand, 1)};
}
}  // namespace

TEST(SimulatedParticipant, MuPowerDropsContralaterallyByTheProfilesDepth) {
  // On trials that show the ERD (consistency 1 here), the mu-band power measured at the
  // contralateral electrode drops by the profile's erd_depth; the ipsilateral one much less.
  for (const char* name : {"skilled", "default"}) {
    ParticipantProfile prof = loadProfileByName(name);
    prof.consistency = 1.0;
    const ErdMeasurement m = measureErd(prof, 3);
    EXPECT_NEAR(m.c3_rhim, prof.erd_depth, 0.1) << name << ": right-hand imagery at C3";
    EXPECT_NEAR(m.c4_lhim, prof.erd_depth, 0.1) << name << ": left-hand imagery at C4";
    EXPECT_LT(m.c4_rhim, 0.4 * prof.erd_depth) << name << ": ipsilateral C4";
    EXPECT_LT(m.c3_lhim, 0.4 * prof.erd_depth) << name << ": ipsilateral C3";
    std::printf("%s: depth %.2f, measured C3/RHIM %.3f, C4/LHIM %.3f; ipsilateral C4/RHIM %.3f, C3/LHIM %.3f\n", name,
                prof.erd_depth, m.c3_rhim, m.c4_lhim, m.c4_rhim, m.c3_lhim);
  }
  const ErdMeasurement none = measureErd(loadProfileByName("unskilled"), 3);
  EXPECT_LT(std::abs(none.c3_rhim), 0.15);
  EXPECT_LT(std::abs(none.c4_lhim), 0.15);
}

namespace {
// Averaged Pz epoch (-200..800 ms) over `n` stimuli 2 s apart, at repetition `rep`.
std::vector<double> p300Average(const std::string& profile, int rep, int n, std::uint64_t seed) {
  SimulatedParticipant p(loadProfileByName(profile), rig::paperMontage(), 1000.0, seed);
  EXPECT_TRUE(p.start(time::Nanos(0)).ok());
  p.setRepetition(rep);
  for (int k = 0; k < n; ++k) p.stimulus(1.0 + 2.0 * k);
  EegChunk c;
  p.generate(static_cast<std::size_t>((2.0 + 2.0 * n) * 1000), c);
  const std::size_t pz = channel(p, "Pz");
  std::vector<double> avg(1000, 0.0);
  for (int k = 0; k < n; ++k) {
    const auto onset = static_cast<std::size_t>((1.0 + 2.0 * k) * 1000);
    double base = 0;
    for (std::size_t i = onset - 200; i < onset; ++i) base += c.at(i, pz);
    base /= 200;
    for (std::size_t i = 0; i < 1000; ++i) avg[i] += (c.at(onset - 200 + i, pz) - base) / n;
  }
  // 1-10 Hz: a 40 ms moving average is enough to find the peak
  std::vector<double> smooth(avg.size(), 0.0);
  for (std::size_t i = 20; i + 20 < avg.size(); ++i)
    smooth[i] = std::accumulate(avg.begin() + static_cast<long>(i) - 20, avg.begin() + static_cast<long>(i) + 20, 0.0) / 40;
  return smooth;
}
std::pair<double, double> peak(const std::vector<double>& epoch) {  // in 200..500 ms after onset
  std::size_t best = 400;
  for (std::size_t i = 400; i <= 700; ++i)
    if (epoch[i] > epoch[best]) best = i;
  return {epoch[best], static_cast<double>(best) - 200.0};
}
}  // namespace

TEST(SimulatedParticipant, P300AtPzPeaksAbout300msAfterEachStimulus) {
  const auto [amp, latency] = peak(p300Average("default", 1, 120, 5));
  EXPECT_GE(latency, 250.0);
  EXPECT_LE(latency, 450.0);
  EXPECT_GT(amp, 3.0);
  std::printf("P300 at Pz: %.1f uV at %.0f ms\n", amp, latency);
}

TEST(SimulatedParticipant, FatigueTrendOverTrialRepetitions) {
  std::vector<double> amps, lats;
  for (int rep = 1; rep <= 5; ++rep) {
    const auto [a, l] = peak(p300Average("fatigued", rep, 60, 10 + rep));
    amps.push_back(a);
    lats.push_back(l);
  }
  EXPECT_LT(amps[4], 0.75 * amps[0]);
  EXPECT_GT(lats[4], lats[0] + 60.0);
  std::printf("fatigued: amplitude %.1f -> %.1f uV, latency %.0f -> %.0f ms\n", amps[0], amps[4], lats[0], lats[4]);
  const auto [a1, l1] = peak(p300Average("default", 1, 60, 30));
  const auto [a5, l5] = peak(p300Average("default", 5, 60, 31));
  EXPECT_NEAR(l5, l1, 40.0);  // no trend without fatigue
}

TEST(SimulatedParticipant, SameSeedSameSamplesWhateverTheChunking) {
  auto run = [](std::uint64_t seed, int chunk_ms) {
    SimulatedParticipant p(loadProfileByName("default"), rig::paperMontage(), 1000.0, seed);
    EXPECT_TRUE(p.start(time::Nanos(0)).ok());
    p.imagine(Intent::kLeftHand, 1.0);
    p.stimulus(1.0);
    EegChunk c;
    for (int t = chunk_ms; t <= 5000; t += chunk_ms) EXPECT_TRUE(p.read(std::chrono::milliseconds(t), c).ok());
    return c.data;
  };
  const auto a = run(7, 10), b = run(7, 250), d = run(8, 10);
  ASSERT_EQ(a.size(), 5001u * 19u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, d);
}

TEST(SimulatedParticipant, ArtefactsAreWhereTheyBelong) {
  ParticipantProfile prof = loadProfileByName("default");
  prof.blink_rate_hz = 1.0;
  SimulatedParticipant p(prof, rig::paperMontage(), 1000.0, 2);
  ASSERT_TRUE(p.start(time::Nanos(0)).ok());
  EegChunk c;
  p.generate(60000, c);
  auto peakAbs = [&](const std::string& l) {
    const std::size_t ch = channel(p, l);
    double m = 0;
    for (std::size_t i = 0; i < c.samples(); ++i) m = std::max(m, std::abs(double(c.at(i, ch))));
    return m;
  };
  EXPECT_GT(peakAbs("Fp1"), 1.5 * peakAbs("O1"));  // blinks at Fp1/Fp2
  // 60 Hz line noise is in the spectrum
  const auto psd = dsp::welch(trace(c, channel(p, "Cz"), 0, 60000), 1000.0, 2048);
  EXPECT_GT(dsp::bandPower(psd, 59, 61), 3.0 * dsp::bandPower(psd, 55, 57));
}

// Issue 19: the paper's S1-S4 change from one session to the next and perform worse online
// than in training; the profile says so per session.
TEST(ParticipantProfile, SessionsOverrideTheSkillAndTheFatigueTrend) {
  const ParticipantProfile s2 = loadProfileByName("paper-s2");
  EXPECT_DOUBLE_EQ(s2.forSession(1).fatigue_amplitude_per_repetition, 0.03);
  EXPECT_DOUBLE_EQ(s2.forSession(3).fatigue_amplitude_per_repetition, -0.03);  // rising in session 3
  EXPECT_DOUBLE_EQ(s2.forSession(9).fatigue_amplitude_per_repetition, -0.03);  // later: the last entry
  EXPECT_DOUBLE_EQ(s2.forSession(3).fatigue_latency_ms_per_repetition, s2.fatigue_latency_ms_per_repetition);
  const ParticipantProfile s3 = loadProfileByName("paper-s3");
  EXPECT_GT(s3.forSession(3).consistency, s3.forSession(1).consistency);  // S3 learnt
  const auto dir = std::filesystem::temp_directory_path() / "sabci_profile_test";
  std::filesystem::create_directories(dir);
  auto error = [&](const std::string& text) -> std::string {
    const auto f = dir / "p.yaml";
    std::ofstream(f) << text;
    try {
      loadProfile(f);
    } catch (const LoadError& e) {
      return std::string(e.what()).substr(f.string().size());
    }
    return "";
  };
  EXPECT_EQ(error("name: x\nsessions:\n  - {erd_depth: 2}\n"), ":3: sessions[0].erd_depth: must be between 0 and 1");
  EXPECT_EQ(error("name: x\nsessions:\n  - {consistency: 0.5}\n  - {mood: 1}\n").substr(0, 24), ":4: sessions[1].mood: un");
  EXPECT_EQ(error("name: x\nsessions: 3\n"), ":2: sessions: expected a list of at most 100 sessions");
  EXPECT_EQ(error("name: x\nmotor_imagery: {online_consistency: 1.5}\n"),
            ":2: motor_imagery.online_consistency: must be between 0 and 1");
  std::filesystem::remove_all(dir);
}

TEST(SimulatedParticipant, OnlineConsistencyGovernsTheErdInManipulationRuns) {
  ParticipantProfile prof;
  prof.erd_depth = 0.6;
  prof.consistency = 1.0;
  prof.online_consistency = 0.0;  // never an ERD once the decoder is online
  const ErdMeasurement training = measureErd(prof, 5, false), online = measureErd(prof, 5, true);
  EXPECT_GT(training.c3_rhim, 0.3);
  EXPECT_GT(training.c4_lhim, 0.3);
  EXPECT_LT(std::abs(online.c3_rhim), 0.15);
  EXPECT_LT(std::abs(online.c4_lhim), 0.15);
  std::printf("mu drop at C3 (RHIM): training %.2f, online %.2f\n", training.c3_rhim, online.c3_rhim);
}
