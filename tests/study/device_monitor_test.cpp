// The device monitor's reads in a real-time run happen on its own reader thread, never as the
// timeline's events: a servo that no longer answers (every read waits out the bus's reply
// timeout, 3 x 20 ms, on a real serial line) turns the robot verdict red with its reason without
// the clock's thread waiting for it; polls that come while the reader is busy are skipped, not
// queued. At --speed max (reads_off_thread off) the same reads are the clock's events.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "sabci/robot/pty_server.hpp"
#include "sabci/robot/simulated_servos.hpp"
#include "sabci/station/station.hpp"
#include "sabci/study/device_monitor.hpp"
#include "support/sim_rig.hpp"

using namespace sabci;
using namespace std::chrono_literals;

namespace {

struct PtyStation {
  time::SystemClock clock;
  time::SystemClock servo_clock;  // the servos' own time, as a real arm's
  robot::SimulatedServoChain chain{servo_clock, test::simServoIds()};
  std::unique_ptr<robot::PtyServoServer> server;
  std::thread serving;
  std::unique_ptr<station::Station> st;
  PtyStation() {
    auto s = robot::PtyServoServer::open(chain);
    EXPECT_TRUE(s.ok());
    server = std::move(*s);
    serving = std::thread([this] { server->serve(); });
    rig::Rig rig = test::simRig();
    rig.robot = rig::DeviceSpec::of(rig::DeviceKind::kDynamixel, server->path());
    station::StationOptions o;
    o.need_camera = false;
    auto opened = station::Station::open(rig, clock, o);
    EXPECT_TRUE(opened.ok()) << (opened.ok() ? "" : opened.error().message);
    if (opened) st = std::move(*opened);
  }
  ~PtyStation() {
    st.reset();
    server->stop();
    serving.join();
  }
};

struct Seen {
  std::mutex mutex;
  std::vector<std::thread::id> threads;
  std::vector<study::Verdict> robot;
  std::vector<std::string> errors;
};

}  // namespace

TEST(DeviceMonitor, InARealTimeRunASilentServosReadsWaitOnTheReaderNotOnTheTimeline) {
  PtyStation p;
  ASSERT_TRUE(p.st);
  study::MonitorSettings ms;
  ms.period_s = 0.05;
  ms.arm_period_s = 0;  // only the snapshots read
  ms.reads_off_thread = true;
  study::DeviceMonitor monitor(*p.st, p.clock, nullptr, ms);
  Seen seen;
  std::thread::id clock_thread;
  p.clock.schedule(p.clock.now(), [&] { clock_thread = std::this_thread::get_id(); });
  p.clock.runUntil(p.clock.now());
  monitor.start([&](const study::DeviceSnapshot& s) {
    std::lock_guard lock(seen.mutex);
    seen.threads.push_back(std::this_thread::get_id());
    seen.robot.push_back(s.robot);
    seen.errors.push_back(s.servo_error);
  });
  p.clock.runUntil(p.clock.now() + 300ms);  // healthy: snapshots arrive
  p.chain.setFault(3, robot::ServoFault::kSilent);
  // The timeline's own events meanwhile: each runs on the clock's thread; none is a read.
  std::atomic<int> ticks{0};
  std::function<void()> tick = [&] {
    ++ticks;
    p.clock.scheduleIn(10ms, tick);
  };
  p.clock.scheduleIn(10ms, tick);
  p.clock.runUntil(p.clock.now() + 1500ms);
  std::atomic<bool> logged{false};
  monitor.afterAction([&](const study::DeviceMonitor::ServoStates& st) {
    EXPECT_FALSE(st.ok()) << "servo 3 does not answer";
    logged = true;
  });
  monitor.stop();  // the robot log's read is made before stop returns
  EXPECT_TRUE(logged.load());

  std::lock_guard lock(seen.mutex);
  ASSERT_GE(seen.threads.size(), 4u);
  for (const auto& id : seen.threads) EXPECT_NE(id, clock_thread) << "a device read ran on the timeline's thread";
  EXPECT_EQ(seen.robot.front().health, study::Health::kOk) << seen.robot.front().reason;
  EXPECT_EQ(seen.robot.back().health, study::Health::kError);
  EXPECT_NE(seen.robot.back().reason.find("servo 3"), std::string::npos) << seen.robot.back().reason;
  EXPECT_GT(monitor.skippedPolls(), 0) << "a read of the silent servo (>= 60 ms) outlasts the 50 ms period";
  EXPECT_GT(ticks.load(), 20);
}

TEST(DeviceMonitor, AtSpeedMaxTheReadsAreTheClocksEvents) {
  time::VirtualClock clock;
  station::StationOptions o;
  o.need_camera = false;
  auto st = station::Station::open(test::simRig(), clock, o);
  ASSERT_TRUE(st.ok()) << st.error().message;
  study::MonitorSettings ms;
  ms.period_s = 0.05;
  study::DeviceMonitor monitor(**st, clock, nullptr, ms);
  std::vector<std::thread::id> threads;
  std::vector<double> at;
  monitor.start([&](const study::DeviceSnapshot& s) {
    threads.push_back(std::this_thread::get_id());
    at.push_back(s.session_s);
  });
  clock.runUntil(clock.now() + 1s);
  monitor.stop();
  ASSERT_EQ(threads.size(), 20u);  // every 50 ms, none skipped
  for (const auto& id : threads) EXPECT_EQ(id, std::this_thread::get_id());
  EXPECT_EQ(monitor.skippedPolls(), 0);
}
