// Decoding: LDA and r² against hand-computed cases, the vote, cross-validation on real and
// simulated data.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <optional>
#include <random>
#include <set>

#include "sabci/decode/classifier.hpp"
#include "sabci/decode/lda.hpp"
#include "sabci/decode/r2_map.hpp"
#include "sabci/eeg/simulated_participant.hpp"
#include "sabci/rig/rig.hpp"

using namespace sabci;
using namespace sabci::decode;

TEST(Lda, HandComputedTwoByTwo) {
  // class 0: (1,2), (2,3), (3,3); class 1: (6,5), (7,8), (8,8)
  // means (2, 8/3) and (7, 7); scatter S0 = [[2, 1], [1, 2/3]], S1 = [[2, 3], [3, 6]];
  // pooled S = (S0 + S1) / (n - 2) = [[1, 1], [1, 5/3]], S⁻¹ = [[5/2, -3/2], [-3/2, 3/2]];
  // w = S⁻¹ (5, 13/3) = (6, -1), b = -w·(μ0 + μ1)/2 = -(54 - 29/3)/2 = -133/6
  Eigen::MatrixXd X(6, 2);
  X << 1, 2, 2, 3, 3, 3, 6, 5, 7, 8, 8, 8;
  const std::vector<int> y{0, 0, 0, 1, 1, 1};
  const Lda m = fitLda(X, y, false);
  EXPECT_NEAR(m.w(0), 6.0, 1e-6);
  EXPECT_NEAR(m.w(1), -1.0, 1e-6);
  EXPECT_NEAR(m.b, -133.0 / 6.0, 1e-6);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(m.predict(X.row(i).transpose()), y[static_cast<std::size_t>(i)]);
}

TEST(Lda, ShrinkageWithMoreFeaturesThanTrialsMatchesTheDirectFormula) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0, 1);
  const int rows = 12, p = 40;
  Eigen::MatrixXd X(rows, p);
  std::vector<int> y(rows);
  for (int i = 0; i < rows; ++i) {
    y[static_cast<std::size_t>(i)] = i % 2;
    for (int j = 0; j < p; ++j) X(i, j) = n(rng) + (i % 2) * (j < 3 ? 1.5 : 0.0);
  }
  const Lda dual = fitLda(X, y, true);  // p > n: through the Gram matrix
  // direct: means, centred data, Ledoit-Wolf γ, Σ = (1-γ) S + γ ν I, w = Σ⁻¹ Δμ
  Eigen::VectorXd mu0 = Eigen::VectorXd::Zero(p), mu1 = Eigen::VectorXd::Zero(p);
  for (int i = 0; i < rows; ++i) (y[static_cast<std::size_t>(i)] ? mu1 : mu0) += X.row(i).transpose() / (rows / 2.0);
  Eigen::MatrixXd Xc = X;
  for (int i = 0; i < rows; ++i) Xc.row(i) -= (y[static_cast<std::size_t>(i)] ? mu1 : mu0).transpose();
  const double g = ledoitWolfShrinkage(Xc);
  EXPECT_NEAR(dual.shrinkage, g, 1e-9);
  Eigen::MatrixXd S = Xc.transpose() * Xc / (rows - 2);
  const double nu = S.trace() / p;
  S = (1 - g) * S + g * nu * Eigen::MatrixXd::Identity(p, p);
  const Eigen::VectorXd w = S.ldlt().solve(mu1 - mu0);
  EXPECT_LT((dual.w - w).norm(), 1e-8 * w.norm());
}

TEST(R2, PointBiserialByHand) {
  // values 1, 2, 3 (class 0) and 4, 5, 6 (class 1): r = 0.8783 (Pearson with the 0/1 labels)
  const double r = std::sqrt(r2({1, 2, 3, 4, 5, 6}, {0, 0, 0, 1, 1, 1}));
  // by hand: mean 3.5, sxx = 17.5, sxy = 1.5 * 3 * 0.5 * 2 = 4.5, syy = 1.5: r = 4.5 / sqrt(26.25)
  EXPECT_NEAR(r, 4.5 / std::sqrt(17.5 * 1.5), 1e-12);
  EXPECT_TRUE(std::isnan(r2({1, 1, 1, 1}, {0, 1, 0, 1})));
}

namespace {
// A simulated training session: trials of LHIM / RHIM / REST cued every 7 s.
eeg::Recording simulatedRecording(const std::string& profile, int trials_per_class, std::uint64_t seed) {
  eeg::SimulatedParticipant p(eeg::loadProfileByName(profile), rig::paperMontage(), 250.0, seed);
  (void)p.start(time::Nanos(0));
  eeg::Recording r;
  r.info = p.info();
  const char* names[] = {"LHIM", "RHIM", "REST"};  // MiClass order, as imagine() reads k % 3
  for (int k = 0; k < 3 * trials_per_class; ++k) {
    const double onset = 3.0 + 7.0 * k;
    p.imagine(static_cast<eeg::Intent>(k % 3), onset, 4.0);
    r.events.push_back({onset, 4.0, names[k % 3], static_cast<std::int64_t>(onset * 250.0)});
  }
  eeg::EegChunk c;
  p.generate(static_cast<std::size_t>((3.0 + 7.0 * 3 * trials_per_class + 2) * 250.0), c);
  r.data = c.data;
  r.samples = static_cast<std::int64_t>(c.samples());
  return r;
}
}  // namespace

TEST(Decode, AccuracyFollowsTheSimulatedParticipantsSkill) {
  const EventMap map{{"LHIM", "LHIM"}, {"RHIM", "RHIM"}, {"REST", "REST"}};
  for (const char* pipeline : {"paper", "csp"}) {
    const auto skilled = makeEpochs({simulatedRecording("skilled", 20, 1)}, map, 0.5, 4.0, 2.0);
    const auto unskilled = makeEpochs({simulatedRecording("unskilled", 20, 1)}, map, 0.5, 4.0, 2.0);
    ASSERT_TRUE(skilled.ok() && unskilled.ok());
    ASSERT_EQ(skilled->classes, (std::vector<std::string>{"LHIM", "REST", "RHIM"}));
    const CvResult a = crossValidate(*skilled, pipeline, 5, 1, 0);
    const CvResult b = crossValidate(*unskilled, pipeline, 5, 1, 0);
    std::printf("%s: skilled %.2f, unskilled %.2f (chance 0.33)\n", pipeline, a.mean_accuracy, b.mean_accuracy);
    EXPECT_GT(a.mean_accuracy, 0.6) << pipeline;
    EXPECT_LT(b.mean_accuracy, 0.5) << pipeline;
    int total = 0;
    for (const auto& row : a.confusion)
      for (int v : row) total += v;
    EXPECT_EQ(total, 60);
  }
}

// Issue 33: the folds on several threads (PipelineOptions::jobs, evaluate --jobs) give the numbers
// of one thread, fold by fold, whatever order the folds finish in (the trial cache shared).
TEST(Decode, FoldsOnThreadsGiveTheNumbersOfOneThread) {
  const EventMap map{{"LHIM", "LHIM"}, {"RHIM", "RHIM"}, {"REST", "REST"}};
  const auto e = makeEpochs({simulatedRecording("skilled", 10, 4)}, map, 0.5, 4.0, 2.0);
  ASSERT_TRUE(e.ok());
  for (const char* pipeline : {"ts-lr", "csp", "mdm"}) {
    PipelineOptions one, three;
    three.jobs = 3;
    const CvResult a = crossValidate(*e, pipeline, 5, 2, 0, one);
    const CvResult b = crossValidate(*e, pipeline, 5, 2, 0, three);
    ASSERT_EQ(a.fold_accuracy.size(), 10u) << pipeline;
    EXPECT_EQ(a.fold_accuracy, b.fold_accuracy) << pipeline;
    EXPECT_EQ(a.confusion, b.confusion) << pipeline;
  }
}

// The folds scikit-learn 1.2's StratifiedKFold(k, shuffle=random_state is not None,
// random_state) gives (test fold of each trial), printed by tests/reference/sklearn_folds.py.
TEST(Decode, StratifiedFoldsAreScikitLearns) {
  struct Case {
    std::vector<int> y;
    int k;
    std::optional<std::uint32_t> seed;
    std::vector<int> fold;
  };
  const std::vector<Case> cases = {
      {{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1}, 5, 0,
       {0, 1, 2, 2, 4, 1, 0, 4, 3, 2, 4, 3, 0, 0, 1, 3, 1, 1, 1, 4, 0, 3, 3, 2, 4, 3, 4, 2, 2, 0}},
      {{0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2}, 5, 7,
       {4, 0, 1, 2, 1, 2, 0, 1, 0, 1, 2, 4, 0, 4, 3, 4, 0, 4, 3, 2, 3, 1, 3, 0, 3, 3, 2, 2, 4, 1}},
      {{1, 0, 0, 1, 2, 2, 1, 0, 1, 1, 2, 0, 0, 1, 2, 1, 0, 2, 2, 1, 0, 0, 0}, 4, 3,
       {2, 3, 0, 3, 1, 1, 2, 1, 3, 1, 2, 0, 2, 0, 2, 0, 0, 0, 3, 1, 1, 3, 2}},
      {{3, 3, 1, 1, 1, 3, 1, 3, 3, 1, 1, 3, 1, 3}, 3, std::nullopt, {0, 0, 0, 0, 1, 0, 1, 1, 1, 1, 2, 2, 2, 2}},
      {{0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1,
        0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1},
       5, 123456789u,
       {4, 1, 0, 0, 2, 0, 1, 4, 2, 2, 2, 4, 0, 3, 1, 1, 2, 0, 3, 3,
        0, 0, 4, 2, 4, 3, 3, 1, 0, 4, 3, 1, 1, 3, 1, 2, 3, 4, 4, 2}},
  };
  for (const auto& c : cases) {
    const auto folds = stratifiedFolds(c.y, c.k, c.seed);
    ASSERT_EQ(folds.size(), static_cast<std::size_t>(c.k));
    std::vector<int> got(c.y.size(), -1);
    for (std::size_t f = 0; f < folds.size(); ++f) {
      EXPECT_TRUE(std::is_sorted(folds[f].begin(), folds[f].end()));
      for (auto i : folds[f]) got[i] = static_cast<int>(f);
    }
    EXPECT_EQ(got, c.fold) << "k " << c.k << " seed " << (c.seed ? static_cast<long>(*c.seed) : -1L);
  }
  // another seed, other folds; the proportions kept
  std::vector<int> labels;
  for (int i = 0; i < 30; ++i) labels.push_back(i % 3);
  EXPECT_NE(stratifiedFolds(labels, 5, 5u), stratifiedFolds(labels, 5, 6u));
  for (const auto& f : stratifiedFolds(labels, 5, 5u)) {
    int count[3] = {0, 0, 0};
    for (auto i : f) ++count[labels[i]];
    EXPECT_EQ(count[0], 2);
    EXPECT_EQ(count[1], 2);
    EXPECT_EQ(count[2], 2);
  }
}

TEST(Decode, SubEpochsSitWhereDocumented) {
  EpochSet e;
  e.fs = 1000;
  e.window_start_s = 0;
  e.window_end_s = 4;
  e.margin_s = 2;
  SubEpochs inside;
  const auto w = inside.windows(e);
  ASSERT_EQ(w.size(), 33u);  // 2 s windows from 0 to 2 s after the cue, every 62.5 ms
  EXPECT_EQ(w.front().first, 2000u);
  EXPECT_EQ(w.back().first, 4000u);
  SubEpochs ending;
  ending.anchor = SubEpochs::Anchor::kEnding;
  const auto v = ending.windows(e);
  ASSERT_EQ(v.size(), 64u);  // the paper's 64, ending every 62.5 ms up to the end of the 4 s epoch
  EXPECT_EQ(v.front().first + v.front().second, 2000u + 63u);  // ends 62.5 ms after the cue (rounded)
  EXPECT_EQ(v.back().first + v.back().second, 6000u);
}

// The paper's Table III rules on a map made by hand: a strong wide peak, a narrow one, a weak one.
TEST(Decode, PaperSelectionFollowsTableIIIRules) {
  R2Map m;
  m.channels = {"C3", "C4", "Cz"};
  for (int f = 1; f <= 70; ++f) m.freqs_hz.push_back(f);
  m.r2 = Eigen::MatrixXd::Zero(3, 70);
  for (int f = 9; f <= 14; ++f) m.r2(0, f - 1) = 0.5;  // C3: a 6 Hz run peaking at 11 Hz
  m.r2(0, 11 - 1) = 0.6;
  m.r2(1, 20 - 1) = 0.4;  // C4: one cell at 20 Hz, neighbours at half or more make a 3 Hz run
  m.r2(1, 19 - 1) = 0.25;
  m.r2(1, 21 - 1) = 0.2;
  m.r2(2, 28 - 1) = 0.35;  // Cz near the top of the search band
  m.r2(2, 27 - 1) = 0.3;
  m.r2(2, 26 - 1) = 0.3;
  m.r2(2, 29 - 1) = 0.3;
  m.r2(2, 40 - 1) = 0.9;  // outside 7-29 Hz: never picked
  m.r2(1, 8 - 1) = 0.1;   // weak: picked only to reach three
  const auto f = selectPaperFeatures(m);
  ASSERT_GE(f.size(), 3u);
  EXPECT_EQ(f[0].channel, 0u);
  EXPECT_DOUBLE_EQ(f[0].lo_hz, 8.0);  // 6 Hz around 11
  EXPECT_DOUBLE_EQ(f[0].hi_hz, 14.0);
  EXPECT_EQ(f[1].channel, 1u);
  EXPECT_DOUBLE_EQ(f[1].lo_hz, 19.0);  // 19-21 at >= 0.2: a 3 Hz run, a 2 Hz band
  EXPECT_DOUBLE_EQ(f[1].hi_hz, 21.0);
  EXPECT_EQ(f[2].channel, 2u);
  EXPECT_DOUBLE_EQ(f[2].lo_hz, 25.0);  // a 4 Hz run 26-29 -> 4 Hz around 28, moved inside 29
  EXPECT_DOUBLE_EQ(f[2].hi_hz, 29.0);
  for (const auto& x : f) {
    EXPECT_GE(x.lo_hz, 7.0);
    EXPECT_LE(x.hi_hz, 29.0);
  }
  EXPECT_LE(f.size(), 5u);
  // after the third, cells below half the first (0.6) are left: the 0.1 at C4 8 Hz is not taken
  for (std::size_t i = 3; i < f.size(); ++i) EXPECT_GE(f[i].r2, 0.3);
}

// Table III's two readings on a simulated session whose ERD is lateralised (C4 for LHIM, C3 for
// RHIM): per pair, each classifier has its own set from its own map; per session, the three share
// one set of 3-5 that holds the best feature of each of the three maps (computed here from the maps
// independently) and so reaches both hemispheres.
TEST(Decode, TableIIIPerSessionIsOneSetFromTheThreeMaps) {
  const EventMap map{{"LHIM", "LHIM"}, {"RHIM", "RHIM"}, {"REST", "REST"}};
  const auto e = makeEpochs({simulatedRecording("skilled", 12, 3)}, map, 0.5, 3.5, 2.0);
  ASSERT_TRUE(e.ok());
  std::vector<std::size_t> all(e->size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  PipelineOptions o;
  o.paper_procedure = true;
  PairwiseClassifier per_pair("paper", o);
  per_pair.fit(*e, all);
  o.paper_feature_set = PipelineOptions::FeatureSet::kPerSession;
  PairwiseClassifier per_session("paper", o);
  per_session.fit(*e, all);

  R2Options raw;
  raw.laplacian = false;  // the paper's maps, the Laplacian after selection
  const auto shared = per_session.pairFeatures();
  ASSERT_EQ(shared.size(), 3u);
  const std::vector<Feature>& set = shared[0].second;
  ASSERT_GE(set.size(), 3u);
  ASSERT_LE(set.size(), 5u);
  auto holds = [&set](const Feature& f) {
    return std::any_of(set.begin(), set.end(), [&f](const Feature& g) {
      return g.channel == f.channel && g.lo_hz == f.lo_hz && g.hi_hz == f.hi_hz;
    });
  };
  std::set<std::string> channels;
  for (const auto& [pair, features] : shared) {
    ASSERT_EQ(features.size(), set.size());  // the same set for each pair
    for (std::size_t k = 0; k < features.size(); ++k) {
      EXPECT_EQ(features[k].channel, set[k].channel);
      EXPECT_DOUBLE_EQ(features[k].lo_hz, set[k].lo_hz);
      EXPECT_DOUBLE_EQ(features[k].hi_hz, set[k].hi_hz);
      EXPECT_GE(features[k].lo_hz, 7.0);
      EXPECT_LE(features[k].hi_hz, 29.0);
      channels.insert(e->channels[features[k].channel]);
    }
    // each map's best feature is in the set (the first of its own Table III selection)
    const auto own = selectPaperFeatures(r2Map(*e, pair.first, pair.second, raw));
    ASSERT_FALSE(own.empty());
    EXPECT_TRUE(holds(own[0])) << e->classes[static_cast<std::size_t>(pair.first)] << " vs "
                               << e->classes[static_cast<std::size_t>(pair.second)];
  }
  EXPECT_TRUE(channels.count("C3") && channels.count("C4")) << "one set for the three pairs reaches both sides";
  // per pair: the pairs' sets differ (LHIM vs REST on C4, REST vs RHIM on C3)
  std::set<std::vector<std::size_t>> distinct;
  for (const auto& [pair, features] : per_pair.pairFeatures()) {
    std::vector<std::size_t> ch;
    for (const auto& f : features) ch.push_back(f.channel);
    distinct.insert(ch);
  }
  EXPECT_GT(distinct.size(), 1u);
  const auto j = per_session.toJson(*e);
  ASSERT_TRUE(j.contains("pairs"));
  for (const auto& p : j["pairs"]) EXPECT_EQ(p["features"].size(), set.size());
}
