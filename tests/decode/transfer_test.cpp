// Issue 31, items 1, 4 and 5: session-to-session transfer by re-centering. The simulated
// participant's session shift moves the cap, not the brain; a re-centred session is centred at the
// identity; the reference's buffer is class-balanced; the online decoder re-centres a new
// session's stream exactly as recentreCausally() re-centres its recording (features to 1e-9, every
// decision the same); and across shifted sessions re-centering recovers what the shift costs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "decode/pipeline_parts.hpp"
#include "sabci/decode/classifier.hpp"
#include "sabci/decode/evaluation.hpp"
#include "sabci/decode/model.hpp"
#include "sabci/decode/online_decoder.hpp"
#include "sabci/decode/recentre.hpp"
#include "sabci/eeg/simulated_participant.hpp"
#include "sabci/rig/rig.hpp"

using namespace sabci;
using namespace sabci::decode;

namespace {

constexpr double kFs = 250;

// A run of the simulated participant `profile` in session `session`: `trials` cues (LHIM, RHIM,
// REST in turn) 7 s apart after a 12 s lead-in, as a recording.
eeg::Recording simulatedRun(const std::string& profile, int session, std::uint64_t seed, int trials = 30,
                            const std::string& file = "run") {
  eeg::SimulatedParticipant p(eeg::loadProfileByName(profile).forSession(session), rig::paperMontage(), kFs, seed);
  (void)p.start(time::Nanos(0));
  eeg::Recording r;
  r.info = p.info();
  r.file = file;
  const char* names[] = {"LHIM", "RHIM", "REST"};  // MiClass order, as imagine() reads k % 3
  for (int k = 0; k < trials; ++k) {
    const double onset = 12.0 + 7.0 * k;
    p.imagine(static_cast<eeg::Intent>(k % 3), onset, 4.0);
    p.stimulus(onset);
    r.events.push_back({onset, 4.0, names[k % 3], static_cast<std::int64_t>(std::llround(onset * kFs))});
  }
  eeg::EegChunk c;
  p.generate(static_cast<std::size_t>((12.0 + 7.0 * trials + 2) * kFs), c);
  r.data = c.data;
  r.samples = static_cast<std::int64_t>(c.samples());
  return r;
}

const EventMap kMap{{"LHIM", "LHIM"}, {"RHIM", "RHIM"}, {"REST", "REST"}};

double rms(const eeg::Recording& r, std::size_t channel) {
  const std::size_t nc = r.info.channelCount();
  double s = 0;
  for (std::int64_t t = 0; t < r.samples; ++t) s += std::pow(r.data[static_cast<std::size_t>(t) * nc + channel], 2);
  return std::sqrt(s / static_cast<double>(r.samples));
}

}  // namespace

TEST(SessionShift, MovesTheCapFromSessionTwoAndLeavesSessionOneAsItWas) {
  // session 1 of the shifted profile is the paper profile's own stream, sample for sample
  const auto base = simulatedRun("paper-s4", 1, 3, 6), one = simulatedRun("paper-s4-shifted", 1, 3, 6);
  ASSERT_EQ(base.data.size(), one.data.size());
  EXPECT_TRUE(std::equal(base.data.begin(), base.data.end(), one.data.begin()));
  // session 2: the same brain through another cap; the same session drawn again is the same cap
  const auto plain2 = simulatedRun("paper-s4", 2, 3, 6), two = simulatedRun("paper-s4-shifted", 2, 3, 6),
             again = simulatedRun("paper-s4-shifted", 2, 3, 6);
  EXPECT_TRUE(std::equal(two.data.begin(), two.data.end(), again.data.begin()));
  EXPECT_FALSE(std::equal(plain2.data.begin(), plain2.data.end(), two.data.begin()));
  // per channel the level changes by the gains and the background, not all by one factor
  std::vector<double> ratio;
  for (std::size_t c = 0; c < 19; ++c) ratio.push_back(rms(two, c) / rms(plain2, c));
  const auto [lo, hi] = std::minmax_element(ratio.begin(), ratio.end());
  EXPECT_GT(*hi / *lo, 1.2) << "the channels' gains differ";
  EXPECT_GT(*lo, 0.5);
  EXPECT_LT(*hi, 2.0);
  // a third session is another placement again
  const auto three = simulatedRun("paper-s4-shifted", 3, 3, 6);
  EXPECT_FALSE(std::equal(three.data.begin(), three.data.end(), two.data.begin()));
}

TEST(SessionReference, TakesTheSameNumberOfTrialsOfEachClass) {
  Recentring r;
  SessionReference ref(r);
  const Eigen::MatrixXd a = Eigen::Vector2d(1, 2).asDiagonal(), b = Eigen::Vector2d(4, 1).asDiagonal();
  EXPECT_TRUE(ref.whitener(2).isIdentity()) << "nothing yet: the identity";
  for (int k = 0; k < 5; ++k) ref.addTrial(a, 0);
  EXPECT_EQ(ref.balancedTrials(), 0u) << "one class alone is the imbalance itself";
  ref.addTrial(b, 2);
  EXPECT_EQ(ref.balancedTrials(), 2u) << "one of each";
  ref.update();
  // the mean of one a and one b: the geometric mean of the diagonals, sqrt(4) = 2 and sqrt(2)
  const Eigen::MatrixXd w = ref.whitener(2);
  EXPECT_NEAR(w(0, 0), 1 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(w(1, 1), 1 / std::pow(2.0, 0.25), 1e-9);
  for (int k = 0; k < 20; ++k) ref.addTrial(b, 2);
  EXPECT_EQ(ref.balancedTrials(), 10u) << "per_class caps each class at 10, so 5 of each";
  for (int k = 0; k < 30; ++k) ref.addRest(Eigen::Matrix2d::Identity());
  EXPECT_EQ(ref.restWindows(), 20u) << "the last 20 rest windows";
}

TEST(Recentring, ASessionReCentredAsAWholeIsCentredAtTheIdentity) {
  auto e = makeEpochs({simulatedRun("paper-s4-shifted", 2, 11, 24)}, kMap, 0.5, 3.5);
  ASSERT_TRUE(e.ok()) << e.error().message;
  Recentring r;
  {
    SessionReference raw(r);
    for (std::size_t t = 0; t < e->size(); ++t) raw.addRest(restCovariance(r, *e, t));
    raw.update();
    const Eigen::MatrixXd w = raw.whitener(static_cast<Eigen::Index>(e->channels.size()));
    EXPECT_GT((w - Eigen::MatrixXd::Identity(w.rows(), w.cols())).cwiseAbs().maxCoeff(), 0.5) << "as recorded: far from I";
  }
  recentreSession(*e, r);
  EXPECT_TRUE(e->recentre.on);
  // the re-centred session's own reference (what it was whitened by, estimated again) is I
  Recentring all = r;
  all.rest_windows = all.per_class = 1000;
  SessionReference whole(all);
  ASSERT_EQ(e->lead_in.size(), 1u);
  whole.addLeadIn(e->lead_in.begin()->second, e->fs);
  for (std::size_t t = 0; t < e->size(); ++t) {
    whole.addRest(restCovariance(r, *e, t));
    whole.addTrial(windowCovariance(r, *e, t), e->label[t]);
  }
  EXPECT_EQ(whole.restWindows(), 24u + 6u) << "each trial's rest and the lead-in's six 1.5 s windows (10 s)";
  // near, not at, the identity: the covariances are OAS-shrunk, and shrinkage towards a multiple of
  // I does not commute with the whitening; as recorded the reference is in µV² (w ~ 1/10 µV)
  whole.update();
  const Eigen::MatrixXd w = whole.whitener(static_cast<Eigen::Index>(e->channels.size()));
  const double off = (w - Eigen::MatrixXd::Identity(w.rows(), w.cols())).cwiseAbs().maxCoeff();
  std::printf("re-centred reference: largest entry of its whitening less I %.3f\n", off);
  EXPECT_LT(off, 0.15);
}

TEST(Recentring, TheStreamOfANewSessionIsReCentredAsItsRecordingIs) {
  // a transfer model of session 1, the gate on; session 2 (another cap) streamed in odd chunks
  std::vector<eeg::Recording> train_runs{simulatedRun("paper-s4-shifted", 1, 21, 30, "s1r1"),
                                         simulatedRun("paper-s4-shifted", 1, 22, 30, "s1r2")};
  auto train = makeEpochs(train_runs, kMap, 0.5, 3.5, kMarginBefore_s, {}, kMarginAfter_s, {}, true);
  ASSERT_TRUE(train.ok()) << train.error().message;
  Recentring r;
  recentreSession(*train, r);
  rejectArtefacts(*train);
  for (const char* pipeline : {"ts-lr", "csp", "mdm"}) {
    SCOPED_TRACE(pipeline);
    PairwiseClassifier clf(pipeline);
    std::vector<std::size_t> all(train->size());
    std::iota(all.begin(), all.end(), std::size_t{0});
    clf.fit(*train, all);
    const nlohmann::json file = clf.toJson(*train);
    ASSERT_TRUE(file.contains("transfer"));
    EXPECT_TRUE(file["transfer"]["recentre"].get<bool>());
    auto model = modelFromJson(nlohmann::json::parse(file.dump()));
    ASSERT_TRUE(model.ok()) << model.error().message;
    EXPECT_TRUE(model->layout.recentre.on);

    const auto rec = simulatedRun("paper-s4-shifted", 2, 23, 30, "s2r1");
    auto test = makeEpochs({rec}, kMap, 0.5, 3.5, kMarginBefore_s, {}, kMarginAfter_s, {}, true);
    ASSERT_TRUE(test.ok());
    ASSERT_EQ(test->size(), 30u);
    recentreCausally(*test, r, {}, &model->layout.gate);
    auto dec = OnlineDecoder::fromModel(*model, rec.info.labels, rec.info.sampling_rate_hz);
    ASSERT_TRUE(dec.ok()) << dec.error().message;
    const std::size_t nc = rec.info.channelCount(), chunk = 37;
    std::size_t next = 0, decided = 0, rejected = 0, correct = 0;
    double worst = 0;
    for (std::int64_t at = 0; at < rec.samples;) {
      auto n = std::min<std::int64_t>(static_cast<std::int64_t>(chunk), rec.samples - at);
      if (next < rec.events.size() && rec.events[next].sample >= at && rec.events[next].sample < at + n) {
        if (rec.events[next].sample > at) {
          n = rec.events[next].sample - at;
        } else {
          dec->beginEpoch(rec.events[next].sample, 0, parseMiClass(rec.events[next].label));
          ++next;
        }
      }
      dec->process(&rec.data[static_cast<std::size_t>(at) * nc], static_cast<std::size_t>(n));
      at += n;
      if (!dec->decisionReady()) continue;
      const OnlineDecision d = dec->takeDecision();
      const std::size_t t = next - 1;
      const GateVerdict v = judge(model->layout.gate, *test, t);
      EXPECT_EQ(!d.rejected.empty(), v.rejected) << "trial " << t;
      ++decided;
      if (v.rejected) {
        ++rejected;
        continue;
      }
      for (std::size_t p = 0; p < clf.pairs().size(); ++p) {
        const auto off = clf.pipeline(p).featureVectors(*test, t);
        const auto on = model->classifier->pipeline(p).featureVectors(dec->lastEpoch(), 0);
        ASSERT_EQ(on.size(), off.size());
        for (std::size_t w = 0; w < off.size(); ++w)
          worst = std::max(worst, (on[w] - off[w]).cwiseAbs().maxCoeff() / std::max(1e-300, off[w].cwiseAbs().maxCoeff()));
      }
      const int o = clf.predict(*test, t);
      EXPECT_EQ(std::string(name(d.decision)), o == kNone ? "NONE" : test->classes[static_cast<std::size_t>(o)]) << "trial " << t;
      correct += o == test->label[t];
    }
    EXPECT_EQ(decided, 30u);
    EXPECT_LE(worst, 1e-9);
    EXPECT_LE(rejected, 3u) << "the lead-in gives the first trial a reference the potato accepts";
    std::printf("%s: session 2 streamed, %zu decided, %zu rejected, %zu correct, largest feature difference %g\n",
                pipeline, decided, rejected, correct, worst);
  }
}

TEST(Recentring, AcrossShiftedSessionsReCenteringRecoversWhatTheShiftCosts) {
  // three sessions of three runs each; each tested with a classifier of the other two
  std::vector<EvaluationSession> sessions;
  for (int s = 1; s <= 3; ++s) {
    std::vector<eeg::Recording> runs;
    for (int k = 0; k < 3; ++k)
      runs.push_back(simulatedRun("paper-s4-shifted", s, static_cast<std::uint64_t>(100 * s + k), 30,
                                  "s" + std::to_string(s) + "r" + std::to_string(k)));
    auto e = makeEpochs(runs, kMap, 0.5, 3.5);
    ASSERT_TRUE(e.ok());
    sessions.push_back({"ses-" + std::to_string(s), std::move(*e)});
  }
  AcrossSessions cross, transfer;
  transfer.protocol = SessionProtocol::kTransfer;
  const std::vector<std::string> pipelines{"ts-lr", "mdm"};
  auto without = evaluateAcrossSessions(sessions, pipelines, cross);
  auto with = evaluateAcrossSessions(sessions, pipelines, transfer);
  ASSERT_TRUE(without.ok()) << without.error().message;
  ASSERT_TRUE(with.ok());
  for (std::size_t p = 0; p < pipelines.size(); ++p) {
    const double a = (*without)[p].points[0].across.mean_accuracy, b = (*with)[p].points[0].across.mean_accuracy;
    std::printf("%s: cross-session %.3f, transfer %.3f\n", pipelines[p].c_str(), a, b);
    EXPECT_EQ((*with)[p].points[0].across.accuracy.size(), 3u) << "one score per tested session";
    EXPECT_GT(b, a + 0.05) << pipelines[p];
    EXPECT_GT(b, 0.5) << "well above chance (1/3)";
  }
  // a session with too few runs for the calibration asked is refused, naming it
  AcrossSessions k3 = transfer;
  k3.calibration_runs = {0, 3};
  const auto refused = evaluateAcrossSessions(sessions, pipelines, k3);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("ses-1 has 3 run(s)"), std::string::npos) << refused.error().message;
}

TEST(Recentring, ProcrustesRotationBringsRotatedClassMeansBack) {
  // class means near the identity (re-centred), the target's rotated by a known R
  Eigen::MatrixXd skew = Eigen::MatrixXd::Zero(6, 6);
  skew(0, 3) = 0.4, skew(1, 4) = -0.3, skew(2, 5) = 0.25, skew(0, 1) = 0.2;
  skew = skew - skew.transpose().eval();
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(6, 6);
  const Eigen::MatrixXd r = (id + 0.5 * skew).partialPivLu().solve(id - 0.5 * skew);  // orthogonal
  std::vector<Eigen::MatrixXd> a, b;
  for (int c = 0; c < 3; ++c) {
    Eigen::VectorXd d(6);
    for (int i = 0; i < 6; ++i) d(i) = 1.0 + 0.4 * std::sin(1.3 * (i + 1) * (c + 1));
    const Eigen::MatrixXd m = d.asDiagonal();
    a.push_back(m);
    b.push_back(r.transpose() * m * r);
  }
  const Eigen::MatrixXd u = procrustesRotation(a, b, 500);
  EXPECT_LT((u * u.transpose() - id).norm(), 1e-9) << "orthogonal";
  double before = 0, after = 0;
  for (int c = 0; c < 3; ++c) {
    before += (a[c] - b[c]).norm();
    after += (a[c] - u * b[c] * u.transpose()).norm();
  }
  std::printf("Procrustes: class means apart %.3f before, %.2e after\n", before, after);
  EXPECT_LT(after, 1e-3 * before);
}

TEST(Recentring, ProcrustesAlignUndoesAStretchAndARotationOfTheSameSession) {
  auto src = makeEpochs({simulatedRun("paper-s4", 1, 5, 24)}, kMap, 0.5, 3.5);
  ASSERT_TRUE(src.ok()) << src.error().message;
  Recentring r;
  recentreSession(*src, r);
  const Eigen::Index n = static_cast<Eigen::Index>(src->channels.size());
  // the target: the same trials, each stretched by its own covariance (C -> C^1.6) and all rotated
  // by a known orthogonal R: what a session of the same brain through another "cap" could look like
  Eigen::MatrixXd skew = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i) skew(i, i + 1) = 0.15 * std::sin(0.7 * static_cast<double>(i + 1));
  skew = skew - skew.transpose().eval();
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd rot = (id + 0.5 * skew).partialPivLu().solve(id - 0.5 * skew);
  EpochSet tgt = *src;
  for (std::size_t t = 0; t < tgt.size(); ++t) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(windowCovariance(r, *src, t));
    const Eigen::VectorXd q = es.eigenvalues().array().max(1e-300).pow(0.3);  // (1.6 - 1) / 2
    tgt.data[t] = rot * es.eigenvectors() * q.asDiagonal() * es.eigenvectors().transpose() * src->data[t];
  }
  std::vector<std::size_t> calibration(24);  // every trial labelled: with fewer, U also fits their noise (n = 21)
  std::iota(calibration.begin(), calibration.end(), std::size_t{0});
  const auto meansApart = [&](const EpochSet& e) {  // Σ_c ||A_c - B_c||: source's and e's class means
    double d = 0;
    for (int c = 0; c < 3; ++c) {
      std::vector<Eigen::MatrixXd> a, b;
      for (std::size_t t = 0; t < e.size(); ++t)
        if (src->label[t] == c) a.push_back(windowCovariance(r, *src, t)), b.push_back(windowCovariance(r, e, t));
      d += (parts::riemannianMean(a) - parts::riemannianMean(b)).norm();
    }
    return d;
  };
  const double before = meansApart(tgt);
  const auto fit = procrustesAlign(*src, tgt, calibration, r);
  const double after = meansApart(tgt);
  std::printf("Procrustes: stretch p %.3f (1/1.6 = %.3f), class means apart %.3f before, %.3f after\n", fit.stretch,
              1 / 1.6, before, after);
  EXPECT_EQ(fit.classes, 3);
  EXPECT_NEAR(fit.stretch, 1 / 1.6, 0.06) << "the dispersion matched back (OAS makes it approximate)";
  EXPECT_LT((fit.rotation * fit.rotation.transpose() - id).norm(), 1e-9) << "orthogonal";
  EXPECT_LT(after, 0.15 * before) << "the target's class means brought back onto the source's";
  // no calibration trial: nothing changes
  EpochSet same = *src;
  const auto none = procrustesAlign(*src, same, {}, r);
  EXPECT_EQ(none.stretch, 1.0);
  EXPECT_EQ((same.data[3] - src->data[3]).norm(), 0.0);
}
