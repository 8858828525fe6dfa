// Issue 31, item 2: co-adaptive decoding (decode/adaptation.hpp). The bias follows the decisions
// as Vidaurre et al. 2011's updates say, within its cap, logging what changed; a trial of a class
// the pair does not hold changes nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "sabci/decode/adaptation.hpp"

using namespace sabci::decode;

namespace {
Adaptation oneAdaptivePair() {
  Adaptation a;
  a.on = true;
  a.rate = 0.1;
  a.cap_sd = 1.0;
  PairAdaptation p;
  p.class_mean = {-2.0, 2.0};  // training: class a at -2, class b at +2, midpoint 0
  p.global_mean = 0.0;
  p.decision_sd = 2.5;
  a.pairs = {p};
  return a;
}
const std::vector<std::pair<int, int>> kPair{{0, 2}};
const std::vector<std::string> kNames{"LHIM", "REST", "RHIM"};
}  // namespace

TEST(Adaptation, UnsupervisedKeepsTheDecisionsCentredWithinTheCap) {
  Adapter ad(oneAdaptivePair());
  EXPECT_EQ(ad.offset(0), 0.0) << "a run starts from the model";
  // the decisions drift by +1 (a shifted session): g <- 0.9 g + 0.1 x 1, offset -(g - 0)
  const std::string log = ad.update(kPair, {1.0}, -1, kNames);
  EXPECT_NEAR(ad.offset(0), -0.1, 1e-12);
  EXPECT_EQ(log, "LHIM-RHIM +0 -> -0.1 unsupervised");
  for (int k = 0; k < 200; ++k) ad.update(kPair, {1.0}, -1, kNames);
  EXPECT_NEAR(ad.offset(0), -1.0, 1e-6) << "converges on the drift";
  // a drift beyond the cap (1 SD = 2.5) stops at it, and says so
  std::string last;
  for (int k = 0; k < 200; ++k) last = ad.update(kPair, {9.0}, -1, kNames);
  EXPECT_NEAR(ad.offset(0), -2.5, 1e-12);
  EXPECT_NE(last.find("(capped)"), std::string::npos) << last;
}

TEST(Adaptation, SupervisedMovesTheBoundaryToTheClassMeansMidpoint) {
  Adapter ad(oneAdaptivePair());
  // class b (index 2) now decides at +4 instead of +2: m_b <- 0.9 x 2 + 0.1 x 4 = 2.2; midpoint
  // (-2 + 2.2) / 2 = 0.1, so the offset -0.1
  const std::string log = ad.update(kPair, {4.0}, 2, kNames);
  EXPECT_NEAR(ad.offset(0), -0.1, 1e-12);
  EXPECT_NE(log.find("supervised"), std::string::npos);
  EXPECT_EQ(log.find("unsupervised"), std::string::npos);
  // a REST trial (index 1) says nothing of LHIM vs RHIM: nothing changes, nothing logged
  EXPECT_EQ(ad.update(kPair, {100.0}, 1, kNames), "");
  EXPECT_NEAR(ad.offset(0), -0.1, 1e-12);
  // a broken decision value changes nothing either
  EXPECT_EQ(ad.update(kPair, {std::nan("")}, 2, kNames), "");
  EXPECT_NEAR(ad.offset(0), -0.1, 1e-12);
}

TEST(Adaptation, ModelFileRoundTrip) {
  const auto j = adaptationJson(oneAdaptivePair());
  EXPECT_EQ(j["on"], true);
  EXPECT_EQ(j["rate"], 0.1);
  EXPECT_EQ(j["pairs"][0]["class_mean"], nlohmann::json::array({-2.0, 2.0}));
  EXPECT_EQ(adaptationJson(Adaptation{})["on"], false);
}

TEST(Adaptation, ARunContinuedFromItsAdaptedStateGoesOnAsOneRun) {
  // a run of 10 trials then 10 more, in one Adapter, against two runs: the second started from
  // the first's now() (what <run>_model-adapted.json holds), through the model file's JSON
  const std::vector<std::pair<double, int>> trials{{1.5, 0}, {3.0, 2}, {-0.5, -1}, {2.0, 2}, {-3.5, 0}, {0.7, -1},
                                                    {4.0, 2}, {-1.0, 0}, {2.5, -1}, {3.3, 2}};
  Adapter one(oneAdaptivePair()), first(oneAdaptivePair());
  for (const auto& [d, c] : trials) one.update(kPair, {d}, c, kNames), first.update(kPair, {d}, c, kNames);
  EXPECT_EQ(first.trialsAdapted(), 10);
  const nlohmann::json saved = adaptationJson(first.now());
  ASSERT_TRUE(saved["pairs"][0].contains("state"));
  Adaptation back;
  back.on = true;
  back.rate = saved["rate"];
  back.cap_sd = saved["cap_sd"];
  PairAdaptation p = oneAdaptivePair().pairs[0];
  p.state = PairAdaptation::State{{saved["pairs"][0]["state"]["class_mean"][0], saved["pairs"][0]["state"]["class_mean"][1]},
                                  saved["pairs"][0]["state"]["global_mean"],
                                  saved["pairs"][0]["state"]["offset"]};
  back.pairs = {p};
  Adapter second(back);
  EXPECT_EQ(second.offset(0), first.offset(0)) << "starts where the first run left";
  EXPECT_NE(second.offset(0), 0.0);
  for (const auto& [d, c] : trials) {
    one.update(kPair, {d + 0.4}, c, kNames);
    second.update(kPair, {d + 0.4}, c, kNames);
    EXPECT_EQ(second.offset(0), one.offset(0));
  }
  EXPECT_EQ(second.now().pairs[0].class_mean, oneAdaptivePair().pairs[0].class_mean) << "training's means (the cap's base) kept";
}
