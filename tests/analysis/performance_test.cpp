// Performance as the paper defines it for each kind of run (sections 3.1-3.5), on hand-made runs.
#include <gtest/gtest.h>

#include "sabci/analysis/performance.hpp"

using namespace sabci;
using namespace sabci::protocol;

namespace {
Protocol make(Bci bci, const std::string& cls) {
  Protocol p;
  p.bci = bci;
  p.classes = {{*parseCue(cls), 4}};
  return p;
}
TrialDecision d(int trial, const std::string& cue, const std::string& decision, const std::string& intent = "") {
  TrialDecision t;
  t.trial = trial;
  t.cue = *parseCue(cue);
  t.decision = *parseDecision(decision);
  t.intent = parseMiClass(intent);
  return t;
}
}  // namespace

TEST(Performance, CuedCountsDecisionsEqualToTheCue) {
  const auto r = analysis::runPerformance(make(Bci::kGoalSelection, "LHIM"),
                                          {d(1, "LHIM", "LHIM"), d(2, "RHIM", "REST"), d(3, "REST", "REST"),
                                           d(4, "RHIM", "NONE")},
                                          {});
  EXPECT_EQ(r.hits, 2);
  EXPECT_EQ(r.stimuli, 4);
  EXPECT_DOUBLE_EQ(r.percent(), 50.0);
}

TEST(Performance, GoalUncuedCountsAgreementWithTheStatedIntent) {
  const auto r = analysis::runPerformance(make(Bci::kGoalSelection, "IMAGINE"),
                                          {d(1, "IMAGINE", "LHIM", "LHIM"), d(2, "IMAGINE", "REST", "RHIM"),
                                           d(3, "IMAGINE", "RHIM", "RHIM")},
                                          {});
  EXPECT_EQ(r.hits, 2);
  EXPECT_EQ(r.stimuli, 3);
}

TEST(Performance, ProcessUncuedCountsStepsCloserAndChangesToY) {
  auto act = [](int trial, double before, double after, bool moved, const char* ax0, const char* ax1) {
    ActionReport a;
    a.trial = trial;
    a.moved = moved;
    a.distance_before_mm = before;
    a.distance_after_mm = after;
    a.axis_before = parseAxis(ax0);
    a.axis_after = parseAxis(ax1);
    return a;
  };
  const auto r = analysis::runPerformance(
      make(Bci::kProcessControl, "IMAGINE"),
      {d(1, "IMAGINE", "RHIM"), d(2, "IMAGINE", "LHIM"), d(3, "IMAGINE", "REST"), d(4, "IMAGINE", "REST"),
       d(5, "IMAGINE", "REST")},
      {act(1, 360, 352, true, "y", "y"),    // closer: counts
       act(2, 352, 360, true, "y", "y"),    // further: does not
       act(3, 360, 360, false, "y", "y"),   // hold: does not
       act(4, 360, 360, false, "x", "y"),   // axis changed to y: counts
       act(5, 360, 360, false, "y", "z")});  // changed away from y: does not
  EXPECT_EQ(r.hits, 2);
  EXPECT_EQ(r.stimuli, 5);
}
