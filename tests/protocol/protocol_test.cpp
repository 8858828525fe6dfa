#include <gtest/gtest.h>

#include "sabci/common/load_error.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/protocol/protocol.hpp"
#include "sabci/time/clock.hpp"

#include <cmath>
#include <limits>

using namespace sabci;
using namespace sabci::protocol;

TEST(Protocol, ThePapersFiveProtocolsLoad) {
  const auto dir = paths::protocolsDir();
  const Protocol t = loadProtocol(dir / "training.yaml");
  EXPECT_EQ(t.stimulusCount(), 30);
  EXPECT_EQ(t.runs_per_session, 5);
  EXPECT_DOUBLE_EQ(t.baseline_s, 15);
  EXPECT_DOUBLE_EQ(t.cross_s, 2);
  EXPECT_DOUBLE_EQ(t.stimulus_s, 4);
  EXPECT_DOUBLE_EQ(t.inter_stimulus_min_s, 2);
  EXPECT_DOUBLE_EQ(t.inter_stimulus_max_s, 4);
  EXPECT_TRUE(t.cued());
  const Protocol pc = loadProtocol(dir / "process-cued.yaml");
  EXPECT_EQ(pc.stimulusCount(), 15);
  EXPECT_EQ(pc.runs_per_session, 3);
  EXPECT_EQ(pc.bci, Bci::kProcessControl);
  const Protocol pu = loadProtocol(dir / "process-uncued.yaml");
  EXPECT_EQ(pu.stimulusCount(), 20);
  EXPECT_FALSE(pu.cued());
  ASSERT_TRUE(pu.home_mm && pu.target_mm);
  EXPECT_DOUBLE_EQ(pu.home_mm->z(), 284.3);
  EXPECT_DOUBLE_EQ(pu.target_mm->y(), 300);
  const Protocol gc = loadProtocol(dir / "goal-cued.yaml");
  EXPECT_DOUBLE_EQ(gc.beep_s, 1);
  EXPECT_DOUBLE_EQ(gc.inter_stimulus_min_s, 27);
  EXPECT_DOUBLE_EQ(gc.inter_stimulus_max_s, 29);
  const Protocol gu = loadProtocol(dir / "goal-uncued.yaml");
  EXPECT_TRUE(gu.ask_intent);
  EXPECT_EQ(gu.stimulusCount(), 15);
}

TEST(Protocol, SeededOrderHas10OfEachClass) {
  const Protocol t = loadProtocol(paths::protocolsDir() / "training.yaml");
  const auto a = stimulusOrder(t, 3), b = stimulusOrder(t, 3), c = stimulusOrder(t, 4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (const MiClass k : kMiClasses) EXPECT_EQ(std::count(a.begin(), a.end(), Cue{k}), 10) << k;
}

namespace {
std::string errorOf(const std::string& yaml) {
  try {
    parseProtocol(yaml, "bad.yaml");
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}
const std::string kHead = "name: x\nbci: any\n";
}  // namespace

TEST(Protocol, BadFilesAreRefusedWithFileLineField) {
  EXPECT_EQ(errorOf(kHead + "stimuli: {classes: {LHIM: 2}}\nstimulus_len: 4\n"),
            "bad.yaml:4: stimulus_len: unknown field (known: name, bci, baseline_s, runs_per_session, stimuli, "
            "pre_stimulus, stimulus_s, inter_stimulus_s, classify, ask_intent, home_mm, target_mm, participant_view, "
            "participant_coordinates)");
  EXPECT_EQ(errorOf(kHead + "baseline_s: -3\nstimuli: {classes: {LHIM: 2}}\n"), "bad.yaml:3: baseline_s: must not be negative");
  EXPECT_EQ(errorOf(kHead + "stimuli:\n  total: 30\n  classes: {LHIM: 10, RHIM: 10, REST: 5}\n"),
            "bad.yaml:4: stimuli.total: is 30 but the classes add up to 25");
  EXPECT_EQ(errorOf(kHead + "stimuli: {classes: {LHIM: 2}}\ninter_stimulus_s: [4, 2]\n"),
            "bad.yaml:4: inter_stimulus_s: max is below min");
  EXPECT_EQ(errorOf(kHead + "stimuli: {classes: {FOOT: 2}}\n"),
            "bad.yaml:3: stimuli.classes.FOOT: unknown class (LHIM, RHIM, REST, IMAGINE)");
  EXPECT_EQ(errorOf("name: x\nbci: mind-control\nstimuli: {classes: {LHIM: 2}}\n"),
            "bad.yaml:2: bci: expected any, process-control or goal-selection");
  EXPECT_EQ(errorOf(kHead + "stimuli: {classes: {IMAGINE: 3, LHIM: 2}}\n"),
            "bad.yaml:3: stimuli.classes: IMAGINE (uncued) cannot be mixed with cued classes");
  EXPECT_EQ(errorOf("bci: any\nstimuli: {classes: {LHIM: 2}}\n"), "bad.yaml:1: name: missing");
}

// Issue 19: what the participant's screen shows, by default the paper's layout for the BCI kind
// (Figure 10: stimulus, axis, robot; Figure 11: stimulus and the transformed image).
TEST(Protocol, ParticipantViewDefaultsToThePapersLayoutsAndIsChecked) {
  using P = ParticipantPane;
  const auto dir = paths::protocolsDir();
  EXPECT_EQ(loadProtocol(dir / "process-cued.yaml").participant_view, (std::vector<P>{P::kStimulus, P::kAxis, P::kRobot}));
  EXPECT_EQ(loadProtocol(dir / "goal-uncued.yaml").participant_view, (std::vector<P>{P::kStimulus, P::kCamera}));
  EXPECT_EQ(loadProtocol(dir / "training.yaml").participant_view, (std::vector<P>{P::kStimulus}));
  // the file may leave it out: the same defaults
  const std::string stim = "stimuli: {classes: {LHIM: 2}}\n";
  EXPECT_EQ(parseProtocol("name: x\nbci: process-control\n" + stim, "p.yaml").participant_view,
            defaultParticipantView(Bci::kProcessControl));
  EXPECT_EQ(parseProtocol("name: x\nbci: goal-selection\n" + stim, "p.yaml").participant_view,
            (std::vector<P>{P::kStimulus, P::kCamera}));
  // or choose: goal selection with the drawn arm beside the transformed image
  EXPECT_EQ(parseProtocol("name: x\nbci: goal-selection\n" + stim + "participant_view: [stimulus, camera, robot]\n", "p.yaml")
                .participant_view,
            (std::vector<P>{P::kStimulus, P::kCamera, P::kRobot}));
  const std::string pc = "name: x\nbci: process-control\n" + stim;
  EXPECT_EQ(errorOf(pc + "participant_view: [stimulus, mirror]\n"),
            "bad.yaml:4: participant_view: unknown pane 'mirror' (stimulus, axis, robot, camera)");
  EXPECT_EQ(errorOf(pc + "participant_view: [stimulus, axis, axis]\n"), "bad.yaml:4: participant_view: 'axis' is listed twice");
  EXPECT_EQ(errorOf(pc + "participant_view: [robot, stimulus]\n"),
            "bad.yaml:4: participant_view: the stimulus comes first (it is always shown)");
  EXPECT_EQ(errorOf(pc + "participant_view: []\n"), "bad.yaml:4: participant_view: expected a list of panes, the stimulus first");
  EXPECT_EQ(errorOf("name: x\nbci: goal-selection\n" + stim + "participant_view: [stimulus, axis]\n"),
            "bad.yaml:4: participant_view: the axis pane belongs to process-control protocols");
  EXPECT_EQ(errorOf(kHead + stim + "participant_view: [stimulus, camera]\n"),
            "bad.yaml:4: participant_view: a training (bci: any) protocol opens no robot or camera: only 'stimulus'");
}

// Issue 16: counts that overflowed int and defeated the total check; .inf that was accepted and
// put the first trial at t = 0 through an undefined cast.
TEST(Protocol, CountsAndDurationsAreBounded) {
  EXPECT_EQ(errorOf(kHead + "stimuli: {classes: {LHIM: 2147483647, RHIM: 2147483647, REST: 2}}\n"),
            "bad.yaml:3: stimuli.classes.LHIM: must be at most 1000");
  EXPECT_EQ(errorOf(kHead + "stimuli: {classes: {LHIM: 600, RHIM: 600}}\n"),
            "bad.yaml:3: stimuli.classes.RHIM: the classes add up to more than 1000 stimuli");
  EXPECT_EQ(errorOf(kHead + "baseline_s: .inf\nstimuli: {classes: {LHIM: 2}}\n"),
            "bad.yaml:3: baseline_s: must be at most 3600 s");
  EXPECT_EQ(errorOf(kHead + "stimuli: {classes: {LHIM: 2}}\nstimulus_s: .nan\n"),
            "bad.yaml:4: stimulus_s: must not be negative");
  EXPECT_EQ(errorOf(kHead + "stimuli: {classes: {LHIM: 2}}\ninter_stimulus_s: [1, .inf]\n"),
            "bad.yaml:4: inter_stimulus_s: must be at most 3600 s");
  EXPECT_EQ(errorOf(kHead + "stimuli: {classes: {LHIM: 2}}\nruns_per_session: 100000\n"),
            "bad.yaml:4: runs_per_session: must be 1..100");
  EXPECT_EQ(errorOf(kHead + "stimuli: {classes: {LHIM: 2}}\nhome_mm: [0, .inf, 3]\n"),
            "bad.yaml:4: home_mm: expected finite coordinates within ±10 m");
  // and time itself saturates instead of an undefined cast
  EXPECT_EQ(sabci::time::fromSeconds(std::numeric_limits<double>::infinity()), sabci::time::Nanos::max());
  EXPECT_EQ(sabci::time::fromSeconds(-1e300), sabci::time::Nanos::min());
  EXPECT_EQ(sabci::time::fromSeconds(std::nan("")), sabci::time::Nanos(0));
  EXPECT_EQ(sabci::time::fromSeconds(1.5), sabci::time::Nanos(1500000000));
}
