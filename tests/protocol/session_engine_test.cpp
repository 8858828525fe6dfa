// The session engine on a VirtualClock: the protocol's timeline to the millisecond, decisions
// at each stimulus end, pause at a trial boundary, abort at once, and recordings ending on a
// whole second.
#include <gtest/gtest.h>

#include <map>

#include "sabci/protocol/session_engine.hpp"

using namespace sabci;
using namespace sabci::protocol;

namespace {

// A clock-paced source of zeros (the engine only needs the samples to flow).
class ZeroSource final : public eeg::EegSource {
 public:
  ZeroSource() { info_.labels = {"C3", "Cz", "C4"}, info_.sampling_rate_hz = 1000; }
  const eeg::StreamInfo& info() const override { return info_; }
  Status start(time::Nanos now) override {
    t0_ = now;
    next_ = 0;
    return {};
  }
  void stop() override {}
  Result<std::size_t> read(time::Nanos now, eeg::EegChunk& out) override {
    const auto due = static_cast<std::int64_t>(time::toSeconds(now - t0_) * 1000.0 + 1e-9) + 1;
    if (due <= next_) return std::size_t{0};
    out.first_index = next_;
    out.channels = 3;
    out.data.assign(static_cast<std::size_t>(due - next_) * 3, 0.0f);
    const auto n = static_cast<std::size_t>(due - next_);
    next_ = due;
    return n;
  }

 private:
  eeg::StreamInfo info_;
  time::Nanos t0_{0};
  std::int64_t next_ = 0;
};

struct Log final : SessionObserver {
  std::vector<SessionEvent> events;
  std::int64_t samples = 0;
  double end = -1;
  bool aborted = false;
  void onEvent(const SessionEvent& e) override { events.push_back(e); }
  void onEeg(const eeg::EegChunk& c) override { samples += static_cast<std::int64_t>(c.samples()); }
  void onFinished(double end_s, bool a) override {
    end = end_s;
    aborted = a;
  }
  std::vector<SessionEvent> of(const std::string& type) const {
    std::vector<SessionEvent> out;
    for (const auto& e : events)
      if (name(e.type) == type) out.push_back(e);
    return out;
  }
};

// A controller whose task takes `task_s` on the clock.
struct SlowController final : Controller {
  time::Clock& clock;
  double task_s;
  std::vector<std::string> seen;
  SlowController(time::Clock& c, double t) : clock(c), task_s(t) {}
  Bci bci() const override { return Bci::kAny; }
  time::EventId pending = 0;
  void prepare(Done done) override { done({}); }
  void act(int trial, Decision d, Done done) override {
    seen.emplace_back(name(d));
    ActionReport r;
    r.trial = trial;
    r.task.kind = ActionKind::kHold;
    r.start_s = clock.nowSeconds();
    pending = clock.scheduleIn(time::fromSeconds(task_s), [this, r, done = std::move(done)]() mutable {
      r.end_s = clock.nowSeconds();
      done(r);
    });
  }
  void cancel() override { clock.cancel(pending); }
};

Protocol training() {
  return parseProtocol(R"(name: t
bci: any
baseline_s: 15
stimuli: {total: 6, classes: {LHIM: 2, RHIM: 2, REST: 2}, order: seeded-random}
pre_stimulus: {cross_s: 2}
stimulus_s: 4
inter_stimulus_s: [2, 4]
classify: false
)",
                       "t.yaml");
}

}  // namespace

TEST(PlanRun, SeededOrderAndRestsWithinTheProtocolRange) {
  const Protocol p = training();
  const auto a = planRun(p, 7), b = planRun(p, 7), c = planRun(p, 8);
  ASSERT_EQ(a.size(), 6u);
  std::map<std::string, int> counts;
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].cue, b[i].cue);
    EXPECT_EQ(a[i].inter_stimulus_s, b[i].inter_stimulus_s);
    EXPECT_GE(a[i].inter_stimulus_s, 2.0);
    EXPECT_LE(a[i].inter_stimulus_s, 4.0);
    differs |= a[i].cue != c[i].cue || a[i].inter_stimulus_s != c[i].inter_stimulus_s;
    ++counts[std::string(name(a[i].cue))];
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(counts, (std::map<std::string, int>{{"LHIM", 2}, {"REST", 2}, {"RHIM", 2}}));
}

TEST(SessionEngine, TimelineFollowsTheProtocolToTheMillisecond) {
  const Protocol p = training();
  const auto plan = planRun(p, 3);
  time::VirtualClock clock;
  ZeroSource src;
  SessionEngine engine(p, plan, clock, src);
  Log log;
  engine.addObserver(&log);
  ASSERT_TRUE(engine.run().ok());
  const auto baseline = log.of("baseline"), cross = log.of("cross"), stim = log.of("stimulus");
  ASSERT_EQ(baseline.size(), 1u);
  EXPECT_EQ(baseline[0].onset_s, 0.0);
  EXPECT_EQ(baseline[0].duration_s, 15.0);
  ASSERT_EQ(cross.size(), 6u);
  ASSERT_EQ(stim.size(), 6u);
  double expected = 15.0;  // hand-computed from the protocol: cross 2 s, stimulus 4 s, then the rest
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(cross[i].onset_s, expected, 1e-9) << i;
    EXPECT_NEAR(stim[i].onset_s, expected + 2.0, 1e-9) << i;
    EXPECT_EQ(stim[i].value, name(plan[i].cue));
    EXPECT_EQ(stim[i].cue, plan[i].cue);
    EXPECT_EQ(stim[i].trial, static_cast<int>(i) + 1);
    expected += 2.0 + 4.0 + plan[i].inter_stimulus_s;
  }
  EXPECT_EQ(log.end, std::ceil(expected - 1e-9));
  EXPECT_EQ(engine.plannedTotalS(), log.end);
  EXPECT_FALSE(log.aborted);
  // every sample from 0 to the end is delivered (the end sample itself too)
  EXPECT_EQ(log.samples, static_cast<std::int64_t>(log.end * 1000) + 1);
  EXPECT_EQ(engine.phase(), Phase::kFinished);
}

TEST(SessionEngine, PauseWaitsForTheTrialBoundaryAndResumeContinues) {
  const Protocol p = training();
  const auto plan = planRun(p, 3);
  time::VirtualClock clock;
  ZeroSource src;
  SessionEngine engine(p, plan, clock, src);
  Log log;
  engine.addObserver(&log);
  // pause during the first stimulus, resume 30 s later
  clock.schedule(time::fromSeconds(18.0), [&] { engine.pause(); });
  clock.schedule(time::fromSeconds(48.0), [&] {
    EXPECT_EQ(engine.phase(), Phase::kPaused);
    engine.resume();
  });
  ASSERT_TRUE(engine.run().ok());
  const auto pause = log.of("pause"), resume = log.of("resume"), stim = log.of("stimulus");
  ASSERT_EQ(pause.size(), 1u);
  ASSERT_EQ(resume.size(), 1u);
  ASSERT_EQ(stim.size(), 6u);  // nothing skipped
  // the first trial ran whole; the pause came at its end (stimulus end + rest)
  EXPECT_NEAR(pause[0].onset_s, 15.0 + 6.0 + plan[0].inter_stimulus_s, 1e-9);
  EXPECT_NEAR(resume[0].onset_s, 48.0, 1e-9);
  EXPECT_NEAR(log.of("cross")[1].onset_s, 49.0, 1e-9);  // 1 s after resume
}

TEST(SessionEngine, AbortStopsAtOnceAndEndsOnAWholeSecond) {
  const Protocol p = training();
  time::VirtualClock clock;
  ZeroSource src;
  SessionEngine engine(p, planRun(p, 3), clock, src);
  Log log;
  engine.addObserver(&log);
  clock.schedule(time::fromSeconds(30.25), [&] { engine.abort(); });
  ASSERT_TRUE(engine.run().ok());
  ASSERT_EQ(log.of("abort").size(), 1u);
  EXPECT_NEAR(log.of("abort")[0].onset_s, 30.25, 1e-9);
  EXPECT_TRUE(log.aborted);
  EXPECT_EQ(log.end, 31.0);
  for (const auto& e : log.events) EXPECT_LE(e.onset_s, 30.25) << e.type;
  EXPECT_TRUE(engine.aborted());
}

TEST(SessionEngine, AClassifiedProtocolNeedsAModel) {
  Protocol p = training();
  p.classify = true;
  time::VirtualClock clock;
  ZeroSource src;
  SessionEngine engine(p, planRun(p, 3), clock, src);
  const Status s = engine.run();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kBadInput);
}

// Issue 16: a gap in the stream is recorded as what it is: the source's incidents become
// events of the session (type eeg_gap, at the gap's onset, with its length).
TEST(SessionEngine, AGapInTheStreamIsAnEventWithItsLength) {
  struct GappySource final : eeg::EegSource {
    ZeroSource inner;
    bool told = false;
    const eeg::StreamInfo& info() const override { return inner.info(); }
    Status start(time::Nanos now) override { return inner.start(now); }
    void stop() override {}
    Result<std::size_t> read(time::Nanos now, eeg::EegChunk& out) override { return inner.read(now, out); }
    std::vector<eeg::EegEvent> takeIncidents() override {
      if (told || inner.info().labels.empty()) return {};
      told = true;
      return {{2.5, 1.25, "eeg_gap", 2500}};
    }
  };
  const Protocol p = training();
  time::VirtualClock clock;
  GappySource src;
  SessionEngine engine(p, planRun(p, 3), clock, src);
  Log log;
  engine.addObserver(&log);
  ASSERT_TRUE(engine.run().ok());
  const auto gaps = log.of("eeg_gap");
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(gaps[0].onset_s, 2.5);
  EXPECT_DOUBLE_EQ(gaps[0].duration_s, 1.25);
}
