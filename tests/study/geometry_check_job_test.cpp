// The geometry check as a job (issue 28, item 1): its stop holds every servo where it is, from the
// thread that stops, whatever the check is doing (opening the bus, moving, waiting for a reply,
// reading back at a pose). 1,000 stops at random moments over the whole check, on the in-process
// simulated bus and on a real serial line (a pty): after the hold no motion packet reaches the
// servos, each servo's goal is its position, and the arm is still a second later.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <random>
#include <thread>

#include "sabci/common/log.hpp"
#include "sabci/robot/dynamixel_bus.hpp"
#include "sabci/robot/pty_server.hpp"
#include "sabci/robot/simulated_servo_bus.hpp"
#include "sabci/study/geometry_check.hpp"
#include "support/sim_rig.hpp"
#include "support/wire_tap.hpp"

using namespace sabci;
using namespace std::chrono_literals;

namespace {

int stops() {
  const char* v = std::getenv("SABCI_GEOMETRY_STOPS");
  return v ? std::max(1, std::atoi(v)) : 1000;
}

// The servos' state once the check has ended: goal vs position, and whether a second later (on
// the servos' clock) any of them moved.
struct Settled {
  int max_goal_error = 0;
  double max_drift = 0;
};
Settled settle(robot::SimulatedServoChain& chain, time::VirtualClock& clock) {
  Settled s;
  std::vector<double> before;
  for (auto id : chain.ids()) {
    chain.withServo(id, [&](robot::SimulatedServo& sv) {
      s.max_goal_error = std::max(s.max_goal_error, std::abs(sv.goalTicks() - static_cast<int>(std::lround(sv.positionTicks()))));
      before.push_back(sv.positionTicks());
      return 0;
    });
  }
  const auto until = clock.now() + 1s;
  while (clock.now() < until) clock.runUntil(until);  // the stop's interrupt may end the first at once
  std::size_t k = 0;
  for (auto id : chain.ids())
    chain.withServo(id, [&](robot::SimulatedServo& sv) {
      s.max_drift = std::max(s.max_drift, std::abs(sv.positionTicks() - before[k++]));
      return 0;
    });
  return s;
}

struct Tally {
  int stopped = 0, completed = 0, moved_before_stop = 0;
};

// Taps the in-process simulated bus when the job opens it and inspects it before it closes.
class SimBusProbe final : public study::GeometryObserver {
 public:
  SimBusProbe(test::Wire& wire, time::VirtualClock& clock) : wire_(wire), clock_(clock) {}
  void onOpened(station::Station& st) override {
    arm = &st.arm();
    chain_ = &dynamic_cast<robot::SimulatedServoBus&>(st.bus()).servos();
    wire_.tap(*chain_);
  }
  void onClosing(station::Station&) override {
    chain_->onInstruction({});
    settled = settle(*chain_, clock_);
    opened = true;
  }
  Settled settled;
  bool opened = false;
  std::atomic<robot::Arm*> arm{nullptr};

 private:
  test::Wire& wire_;
  time::VirtualClock& clock_;
  robot::SimulatedServoChain* chain_ = nullptr;
};

study::GeometryCheckConfig config(time::Clock& clock, rig::Rig rig) {
  study::GeometryCheckConfig c;
  c.rig = std::move(rig);
  c.clock = &clock;
  c.speed_dps = 300;
  return c;
}

// When a stop comes: after a wall-clock delay from the start (any moment, the bus's opening
// included), or once the servos have seen so many instructions (a moment of the check itself,
// whatever the machine's load does to wall-clock delays).
struct Moment {
  std::chrono::microseconds delay{0};
  int packets = -1;  // >= 0: by instructions seen
};
Moment momentOf(int i, std::mt19937& rng, long whole_us, int whole_packets) {
  if (i % 2 == 0) return {std::chrono::microseconds(std::uniform_int_distribution<long>(0, whole_us)(rng)), -1};
  return {{}, std::uniform_int_distribution<int>(0, whole_packets)(rng)};
}

// One check, stopped from this thread at moment `m`.
template <class Inspect>
void stopAt(const study::GeometryCheckConfig& c, Moment m, test::Wire& wire, Tally& t,
            study::GeometryObserver* observer, Inspect inspect) {
  auto job = study::GeometryCheck::open(c);
  ASSERT_TRUE(job.ok()) << job.error().message;
  if (observer) (*job)->addObserver(observer);
  Result<std::vector<robot::GeometryReading>> r = makeError(ErrorCode::kAborted, "not run");
  std::atomic<bool> ended{false};
  std::thread worker([&] {
    r = (*job)->start();
    ended = true;
  });
  const auto until = std::chrono::steady_clock::now() + m.delay;
  if (m.packets >= 0) {
    while (wire.packets.load() < m.packets && !ended.load()) {
    }
  } else {
    while (std::chrono::steady_clock::now() < until) {
    }
  }
  (*job)->emergencyStop();
  EXPECT_TRUE((*job)->stopEngaged());
  worker.join();
  if (r) {
    ++t.completed;  // the stop came after the check had ended
  } else {
    EXPECT_EQ(r.error().code, ErrorCode::kAborted) << r.error().message;
    ++t.stopped;
  }
  const int after = wire.motionAfterHold();
  if (after >= 0) EXPECT_EQ(after, 0) << "motion packets after the hold: " << wire.text();
  if (wire.motion() > 0 && !r) ++t.moved_before_stop;
  inspect(!r.ok());
  wire.clear();
}

}  // namespace

TEST(GeometryCheckJob, RunsWholeOnAVirtualClockAndReadsEveryPoseBack) {
  time::VirtualClock clock;
  test::Wire wire;
  SimBusProbe probe(wire, clock);
  auto job = study::GeometryCheck::open(config(clock, test::simRig()));
  ASSERT_TRUE(job.ok()) << job.error().message;
  (*job)->addObserver(&probe);
  const auto r = (*job)->start();
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->size(), (*job)->poses().size());
  EXPECT_GE(r->size(), 4u);
  for (const auto& g : *r) EXPECT_LT(g.tracking_mm, 10.0) << g.pose.name;
  const study::JobProgress p = (*job)->jobProgress();
  EXPECT_EQ(p.done, p.total);
  EXPECT_FALSE(p.stop_engaged);
  EXPECT_EQ((*job)->start().error().code, ErrorCode::kRefused) << "once";
}

TEST(GeometryCheckJob, StepByStepWaitsAtEachPoseUntilNext) {
  time::VirtualClock clock;
  auto c = config(clock, test::simRig());
  c.step = true;
  auto job = study::GeometryCheck::open(c);
  ASSERT_TRUE(job.ok());
  struct Count final : study::GeometryObserver {
    std::atomic<int> poses{0};
    void onPose(const robot::GeometryReading&, std::size_t, std::size_t) override { ++poses; }
  } count;
  (*job)->addObserver(&count);
  Result<std::vector<robot::GeometryReading>> r = makeError(ErrorCode::kAborted, "not run");
  std::thread worker([&] { r = (*job)->start(); });
  for (std::size_t i = 0; i < (*job)->poses().size(); ++i) {
    while (!(*job)->waitingAtPose() || count.poses.load() < static_cast<int>(i) + 1) std::this_thread::sleep_for(1ms);
    std::this_thread::sleep_for(2ms);
    EXPECT_EQ(count.poses.load(), static_cast<int>(i) + 1) << "the arm waits at pose " << i;
    EXPECT_TRUE((*job)->waitingAtPose());
    (*job)->next();
  }
  worker.join();
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->size(), (*job)->poses().size());
}

TEST(GeometryCheckJob, AStopAtAnyMomentHoldsTheArmOnTheSimulatedBus) {
  // how long a whole check takes here, on the servos' virtual clock: the stops fall within it
  time::VirtualClock clock0;
  test::Wire wire0;
  SimBusProbe probe0(wire0, clock0);
  auto job0 = study::GeometryCheck::open(config(clock0, test::simRig()));
  ASSERT_TRUE(job0.ok());
  (*job0)->addObserver(&probe0);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE((*job0)->start().ok());
  const auto whole = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0);
  const int whole_packets = wire0.packets.load();
  ASSERT_GT(whole_packets, 20);
  const log::Level level = log::stderrLevel();
  log::setStderrLevel(log::Level::kError);
  std::mt19937 rng(28);
  Tally t;
  const int n = stops();
  for (int i = 0; i < n && !HasFailure(); ++i) {
    SCOPED_TRACE("stop " + std::to_string(i));
    time::VirtualClock clock;
    test::Wire wire;
    SimBusProbe probe(wire, clock);
    const Moment m = momentOf(i, rng, whole.count(), whole_packets);
    // A whole check here is half a millisecond of CPU: a stopping thread that the machine's load
    // delays would land after it. At an instruction's moment the servos wait (a second at most)
    // until the stop has engaged: the stop comes between that instruction and the next.
    if (m.packets > 0)
      wire.after_packet = [&probe, k = m.packets](int n) {
        if (n != k) return;
        const auto limit = std::chrono::steady_clock::now() + 1s;
        while (!(probe.arm.load() && probe.arm.load()->stopEngaged()) && std::chrono::steady_clock::now() < limit) {
        }
      };
    stopAt(config(clock, test::simRig()), m, wire, t, &probe, [&](bool stopped) {
      if (!probe.opened || !stopped) return;  // stopped before the bus was open: nothing moved
      EXPECT_LE(probe.settled.max_goal_error, 1) << "each servo's goal is where it is";
      EXPECT_LE(probe.settled.max_drift, 1.0) << "the arm is still a second later";
    });
  }
  log::setStderrLevel(level);
  std::printf("simulated bus: a whole check takes %lld us; %d stops: %d during the check (%d after moves were sent), "
              "%d after it\n",
              static_cast<long long>(whole.count()), n, t.stopped, t.moved_before_stop, t.completed);
  EXPECT_EQ(t.stopped + t.completed, n);
  EXPECT_GT(t.moved_before_stop, n / 4) << "many stops should fall while the arm moves";
}

TEST(GeometryCheckJob, AStopAtAnyMomentHoldsTheArmOnASerialLine) {
  time::VirtualClock clock;  // the servos' and the job's: moves take virtual time, bytes real time
  robot::SimulatedServoChain chain(clock, test::simServoIds());
  test::Wire wire;
  auto server = robot::PtyServoServer::open(chain);
  ASSERT_TRUE(server.ok()) << server.error().message;
  std::thread serving([&] { (*server)->serve(); });
  rig::Rig rig = test::simRig();
  rig.robot = rig::DeviceSpec::of(rig::DeviceKind::kDynamixel, (*server)->path());
  auto c = config(clock, rig);
  c.reply_timeout = 100ms;
  {
    auto job0 = study::GeometryCheck::open(c);
    ASSERT_TRUE(job0.ok());
    wire.tap(chain);
    const auto t0 = std::chrono::steady_clock::now();
    const auto whole_r = (*job0)->start();
    ASSERT_TRUE(whole_r.ok()) << whole_r.error().message;
    const auto whole = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0);
    const int whole_packets = wire.packets.load();
    ASSERT_GT(whole_packets, 20);
    wire.clear();
    const log::Level level = log::stderrLevel();
    log::setStderrLevel(log::Level::kError);
    std::mt19937 rng(29);
    Tally t;
    const int n = stops();
    for (int i = 0; i < n && !HasFailure(); ++i) {
      SCOPED_TRACE("stop " + std::to_string(i));
      // a check after the first starts from where the last was held: shorter; stops in its first half
      stopAt(c, momentOf(i, rng, whole.count() / 2, whole_packets / 2), wire, t, nullptr, [&](bool stopped) {
        const Settled s = settle(chain, clock);
        if (!stopped) return;  // the check ended at home, within the arm's tolerance
        EXPECT_LE(s.max_goal_error, 1) << "each servo's goal is where it is";
        EXPECT_LE(s.max_drift, 1.0) << "the arm is still a second later";
      });
    }
    chain.onInstruction({});
    log::setStderrLevel(level);
    std::printf("pty: a whole check takes %lld us; %d stops: %d during the check (%d after moves were sent), %d after it\n",
                static_cast<long long>(whole.count()), n, t.stopped, t.moved_before_stop, t.completed);
    EXPECT_EQ(t.stopped + t.completed, n);
    EXPECT_GT(t.moved_before_stop, n / 4) << "many stops should fall while the arm moves";
  }
  (*server)->stop();
  serving.join();
}

TEST(GeometryCheckJob, AnUnreachablePoseIsRefusedBeforeTheBusIsOpened) {
  study::GeometryCheckConfig c;
  c.rig = test::simRig();
  c.clearance_mm = 2000;  // two metres above the table: out of the arm's reach
  const auto job = study::GeometryCheck::open(c);
  ASSERT_FALSE(job.ok());
  EXPECT_NE(job.error().message.find("target"), std::string::npos) << job.error().message;
}

TEST(JobSlot, HoldsOneJobAndItsStopReachesIt) {
  time::VirtualClock clock;
  auto a = study::GeometryCheck::open(config(clock, test::simRig()));
  auto b = study::GeometryCheck::open(config(clock, test::simRig()));
  ASSERT_TRUE(a.ok() && b.ok());
  std::shared_ptr<study::Job> ja = std::move(*a), jb = std::move(*b);
  study::JobSlot slot;
  EXPECT_FALSE(slot.emergencyStop()) << "no job";
  EXPECT_TRUE(slot.take(ja));
  EXPECT_FALSE(slot.take(jb)) << "one at a time";
  EXPECT_TRUE(slot.emergencyStop());
  EXPECT_TRUE(ja->stopEngaged());
  EXPECT_FALSE(jb->stopEngaged());
  slot.release(jb.get());
  EXPECT_EQ(slot.current(), ja);
  slot.release(ja.get());
  EXPECT_FALSE(slot.busy());
}
