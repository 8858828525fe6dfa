// The artefact gate (issue 31, decode/artefact_gate.hpp): only EEG channels are features, the EOG
// regression recovers a known spread, the Riemannian potato rejects an artefact and keeps clean
// epochs, and the model file records the gate with every field checked.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "sabci/decode/artefact_gate.hpp"
#include "sabci/decode/classifier.hpp"
#include "sabci/decode/epochs.hpp"
#include "sabci/decode/model.hpp"
#include "sabci/eeg/montage.hpp"

using namespace sabci;
using namespace sabci::decode;

TEST(ArtefactGate, ChannelKindsFromTheirLabels) {
  using eeg::montage::ChannelKind;
  using eeg::montage::kindOf;
  EXPECT_EQ(kindOf("C3"), ChannelKind::kEeg);
  EXPECT_EQ(kindOf("Fc5."), ChannelKind::kEeg);
  EXPECT_EQ(kindOf("Channel 1"), ChannelKind::kEeg);  // says nothing else: an EEG's
  EXPECT_EQ(kindOf("HEOG"), ChannelKind::kEog);
  EXPECT_EQ(kindOf("EOG:ch01"), ChannelKind::kEog);
  EXPECT_EQ(kindOf("veog"), ChannelKind::kEog);
  EXPECT_EQ(kindOf("EMG left"), ChannelKind::kEmg);
  EXPECT_EQ(kindOf("EKG"), ChannelKind::kEcg);
  EXPECT_EQ(kindOf("Status"), ChannelKind::kMisc);
  EXPECT_STREQ(eeg::montage::kindName(ChannelKind::kEog), "EOG");
}

namespace {
// A recording of C3, C4, Cz, HEOG, VEOG, EMG1 at 250 Hz: the gaze (steps held a second or two)
// and blinks spread into the EEG with known factors, besides independent background noise.
constexpr double kFs = 250;
const Eigen::Matrix<double, 2, 3> kSpread = (Eigen::Matrix<double, 2, 3>() << -0.30, 0.25, 0.05, 0.10, 0.12, 0.20).finished();

eeg::Recording eyesRecording(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  eeg::Recording r;
  r.info.labels = {"C3", "C4", "Cz", "HEOG", "VEOG", "EMG1"};
  r.info.sampling_rate_hz = kFs;
  const std::int64_t samples = static_cast<std::int64_t>(240 * kFs);
  r.samples = samples;
  r.data.resize(static_cast<std::size_t>(samples) * 6);
  double gaze = 0, next_gaze = 0, blink_at = -1, next_blink = 1.0;
  for (std::int64_t s = 0; s < samples; ++s) {
    const double t = static_cast<double>(s) / kFs;
    if (t >= next_gaze) {
      gaze = 100 * (u(rng) - 0.5);
      next_gaze = t + 0.5 + 1.5 * u(rng);
    }
    if (t >= next_blink) {
      blink_at = t;
      next_blink = t + 2 + 4 * u(rng);
    }
    const double bt = t - blink_at;
    const double blink = blink_at >= 0 && bt < 0.3 ? 150 * std::pow(std::sin(M_PI * bt / 0.3), 2) : 0.0;
    float* row = &r.data[static_cast<std::size_t>(s) * 6];
    row[3] = static_cast<float>(gaze + 2 * n(rng));
    row[4] = static_cast<float>(blink + 2 * n(rng));
    for (int c = 0; c < 3; ++c) row[c] = static_cast<float>(kSpread(0, c) * gaze + kSpread(1, c) * blink + 8 * n(rng));
    row[5] = static_cast<float>(20 * n(rng));
  }
  for (int k = 0; k < 40; ++k) {
    const double onset = 4.0 + 5.5 * k;
    r.events.push_back({onset, 4.0, k % 2 ? "RHIM" : "LHIM", static_cast<std::int64_t>(onset * kFs)});
  }
  return r;
}
const EventMap kMap{{"LHIM", "LHIM"}, {"RHIM", "RHIM"}};
}  // namespace

TEST(ArtefactGate, OnlyEegChannelsAreCutAndTheEogRegressionRecoversTheSpread) {
  const auto r = eyesRecording(3);
  auto off = makeEpochs({r}, kMap, 0.5, 3.5);
  ASSERT_TRUE(off.ok());
  EXPECT_EQ(off->channels.size(), 6u) << "without the gate every channel, EOG and EMG too";
  EXPECT_FALSE(off->gate.on);
  auto on = makeEpochs({r}, kMap, 0.5, 3.5, kMarginBefore_s, {}, kMarginAfter_s, {}, true);
  ASSERT_TRUE(on.ok()) << on.error().message;
  EXPECT_EQ(on->channels, (std::vector<std::string>{"C3", "C4", "Cz"}));
  ASSERT_TRUE(on->gate.eog.has_value());
  EXPECT_EQ(on->gate.eog->eog, (std::vector<std::string>{"HEOG", "VEOG"}));
  const Eigen::MatrixXd& b = on->gate.eog->b;
  ASSERT_EQ(b.rows(), 2);
  ASSERT_EQ(b.cols(), 3);
  for (int k = 0; k < 2; ++k)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(b(k, c), kSpread(k, c), 0.01) << k << " " << c;
  // the corrected epoch holds the EEG's own noise, not the eyes: its variance is the 8 µV noise's
  const Eigen::MatrixXd& x = on->data[5];
  const double var = (x.row(0).array() - x.row(0).mean()).square().mean();
  EXPECT_NEAR(std::sqrt(var), 8.0, 1.5);
  const Eigen::MatrixXd& raw = off->data[5];
  EXPECT_GT((raw.row(0).array() - raw.row(0).mean()).square().mean(), 2 * var) << "the eyes were in it before";
}

TEST(ArtefactGate, ARecordingWithoutEegChannelsIsRefused) {
  auto r = eyesRecording(1);
  r.info.labels = {"EOG1", "EOG2", "EOG3", "HEOG", "VEOG", "EMG1"};
  auto e = makeEpochs({r}, kMap, 0.5, 3.5, kMarginBefore_s, {}, kMarginAfter_s, {}, true);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("no EEG channels"), std::string::npos);
}

namespace {
// Trials of 4 channels of white noise with one covariance; `pop` trials get a channel 8 times larger.
EpochSet noiseEpochs(int trials, std::vector<int> pop, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0, 1);
  EpochSet e;
  e.channels = {"C3", "C4", "Cz", "Pz"};
  e.fs = 250;
  e.classes = {"LHIM", "RHIM"};
  e.window_start_s = 0.5;
  e.window_end_s = 3.5;
  e.margin_s = 1;
  const Eigen::Index len = static_cast<Eigen::Index>((1 + 3) * 250);
  for (int t = 0; t < trials; ++t) {
    Eigen::MatrixXd x(4, len);
    for (Eigen::Index c = 0; c < 4; ++c)
      for (Eigen::Index s = 0; s < len; ++s) x(c, s) = 10 * n(rng) + (c == 1 ? 5 * x(0, s) / 10 : 0.0);
    if (std::find(pop.begin(), pop.end(), t) != pop.end()) x.row(2) *= 8;
    e.data.push_back(x);
    e.label.push_back(t % 2);
    e.source.push_back("synthetic");
  }
  e.gate.on = true;
  return e;
}
}  // namespace

TEST(ArtefactGate, ThePotatoRejectsTheArtefactAndKeepsCleanEpochs) {
  EpochSet e = noiseEpochs(40, {7, 23}, 2);
  const auto fit = fitPotato(e);
  EXPECT_EQ(fit.rejected, (std::vector<std::size_t>{7, 23}));
  ArtefactGate g;
  g.on = true;
  g.potato = fit.potato;
  const EpochSet fresh = noiseEpochs(6, {4}, 99);
  int accepted = 0;
  for (std::size_t t = 0; t < fresh.size(); ++t) {
    const GateVerdict v = judge(g, fresh, t);
    if (t == 4) {
      EXPECT_TRUE(v.rejected) << v.z;
      EXPECT_NE(v.reason.find("potato z"), std::string::npos) << v.reason;
      EXPECT_NE(v.reason.find("> 3"), std::string::npos) << v.reason;
    } else {
      accepted += !v.rejected;
    }
  }
  EXPECT_EQ(accepted, 5);
  g.on = false;  // off: nothing is ever rejected
  EXPECT_FALSE(judge(g, fresh, 4).rejected);
  // the training leaves the rejected trials out and keeps the potato
  const auto dropped = rejectArtefacts(e);
  EXPECT_EQ(dropped, (std::vector<std::size_t>{7, 23}));
  EXPECT_EQ(e.size(), 38u);
  ASSERT_TRUE(e.gate.potato.has_value());
  EXPECT_TRUE(rejectArtefacts(e).empty()) << "fitted once";
  EpochSet two = noiseEpochs(2, {1}, 5);  // too few for a mean: no potato, nothing rejected
  EXPECT_TRUE(rejectArtefacts(two).empty());
  EXPECT_FALSE(two.gate.potato.has_value());
  EXPECT_FALSE(judge(two.gate, two, 1).rejected);
}

TEST(ArtefactGate, TheModelFileRecordsTheGateAndEveryFieldIsChecked) {
  auto e = makeEpochs({eyesRecording(4)}, kMap, 0.5, 3.5, kMarginBefore_s, {}, kMarginAfter_s, {}, true);
  ASSERT_TRUE(e.ok());
  rejectArtefacts(*e);
  PairwiseClassifier clf("csp");
  std::vector<std::size_t> all(e->size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  clf.fit(*e, all);
  const nlohmann::json j = nlohmann::json::parse(clf.toJson(*e).dump());
  ASSERT_TRUE(j.contains("artefact_gate"));
  EXPECT_EQ(j["artefact_gate"]["on"], true);
  EXPECT_EQ(j["artefact_gate"]["eog_regression"]["eog"], nlohmann::json({"HEOG", "VEOG"}));
  auto m = modelFromJson(j);
  ASSERT_TRUE(m.ok()) << m.error().message;
  ASSERT_TRUE(m->layout.gate.eog && m->layout.gate.potato);
  EXPECT_LT((m->layout.gate.eog->b - e->gate.eog->b).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(m->layout.gate.potato->threshold, 3.0);
  auto expectBad = [&](nlohmann::json bad, const std::string& field) {
    auto r = modelFromJson(bad);
    ASSERT_FALSE(r.ok()) << field;
    EXPECT_NE(r.error().message.find(field), std::string::npos) << r.error().message;
  };
  auto bad = j;
  bad["artefact_gate"]["potato"]["threshold_z"] = -1;
  expectBad(bad, "artefact_gate.potato.threshold_z");
  bad = j;
  bad["artefact_gate"]["eog_regression"]["eog"] = {"C3", "VEOG"};
  expectBad(bad, "artefact_gate.eog_regression.eog");
  bad = j;
  bad["artefact_gate"]["eog_regression"]["b"] = {{1.0, 2.0}};
  expectBad(bad, "artefact_gate.eog_regression.b");
  bad = j;
  bad["artefact_gate"]["on"] = "yes";
  expectBad(bad, "artefact_gate.on");
  // a model from before the gate decodes as it did: no gate
  bad = j;
  bad.erase("artefact_gate");
  auto old = modelFromJson(bad);
  ASSERT_TRUE(old.ok());
  EXPECT_FALSE(old->layout.gate.on);
}
