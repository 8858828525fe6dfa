// The emergency stop is one latch where the bytes leave (issue 17): one thread sends moves in a
// loop, another engages the stop; after the hold packet no goal, speed or torque-on write may
// appear on the wire. On the in-process simulated bus and on a real serial line (a pty).
#include <gtest/gtest.h>

#include "support/sim_rig.hpp"
#include "support/wire_tap.hpp"

#include <cstdlib>
#include <mutex>
#include <random>
#include <thread>

#include "sabci/common/log.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/robot/arm.hpp"
#include "sabci/robot/ax18a.hpp"
#include "sabci/robot/dynamixel_bus.hpp"
#include "sabci/robot/pty_server.hpp"
#include "sabci/robot/serial_port.hpp"
#include "sabci/robot/simulated_servo_bus.hpp"
#include "sabci/robot/stop_latch.hpp"

using namespace sabci;
using namespace sabci::robot;
using namespace std::chrono_literals;
namespace p1 = protocol1;

namespace {

const kinematics::ArmModel& model() { return test::armModel(); }
using test::simRig;
std::vector<std::uint8_t> rigIds() { return test::simServoIds(); }
int iterations(const char* var, int fallback) {
  const char* v = std::getenv(var);
  return v ? std::max(1, std::atoi(v)) : fallback;
}

using test::Wire;

struct Tally {
  int iterations = 0, moves_before_stop = 0, iterations_with_a_race_window = 0;
};

// One thread moves the arm between two poses (and also writes goals on the bus directly, as any
// other code might); the test thread engages the stop after a random delay.
Tally hammer(Arm& arm, Wire& wire, int n, int max_delay_us) {
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> delay(0, max_delay_us);
  const log::Level level = log::stderrLevel();
  log::setStderrLevel(log::Level::kError);  // one "EMERGENCY STOP" warning per iteration otherwise
  Tally t;
  const std::vector<Eigen::Vector3d> poses{{0, 250, 0}, {60, 230, 40}};
  for (int i = 0; i < n; ++i) {
    arm.releaseStop();
    wire.clear();
    const std::uint64_t refused_before = arm.bus().refused();
    std::atomic<int> moves{0};
    std::thread mover([&] {
      for (int k = 0;; ++k) {
        const Status s = arm.moveTo(poses[k % 2]);
        if (s.ok()) {
          ++moves;
          continue;
        }
        if (s.error().code == ErrorCode::kRefused && arm.stopEngaged()) break;
        ADD_FAILURE() << s.error().message;
        break;
      }
      // and straight onto the bus, after the stop: refused there too
      const std::vector<p1::SyncEntry> goal{{1, {0x00, 0x02, 0x40, 0x00}}};
      EXPECT_FALSE(arm.bus().syncWrite(ax18a::kGoalPosition, 4, goal).ok());
      const std::uint8_t on = 1;
      EXPECT_FALSE(arm.bus().write(2, ax18a::kTorqueEnable, std::span(&on, 1)).ok());
    });
    // The stop falls anywhere within a move: after the first one, a random part of a move's time.
    while (moves.load() == 0 && !arm.stopEngaged()) std::this_thread::yield();
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(delay(rng));
    while (std::chrono::steady_clock::now() < until) {
    }
    arm.emergencyStop();
    mover.join();
    // A reply means the servos have taken everything sent before it (the hold is a broadcast
    // without one): on a serial line the last bytes may still be on their way.
    EXPECT_TRUE(arm.bus().ping(1).ok());
    const int after = wire.motionAfterHold();
    EXPECT_EQ(after, 0) << "iteration " << i << ": " << after << " motion packets after the hold";
    if (after != 0) break;
    ++t.iterations;
    t.moves_before_stop += moves.load();
    // a move that passed the arm's own check before the stop and was refused at the latch
    if (arm.bus().refused() - refused_before > 2) ++t.iterations_with_a_race_window;
  }
  log::setStderrLevel(level);
  return t;
}

}  // namespace

TEST(StopLatch, PassesReadsAndTorqueOffOnlyWhileEngaged) {
  time::SystemClock clock;
  SimulatedServoBus bus(clock, rigIds());
  StopLatch latch(bus);
  const std::uint8_t off = 0, on = 1;
  const std::vector<p1::SyncEntry> goal{{1, {0x00, 0x02}}};
  ASSERT_TRUE(latch.syncWrite(ax18a::kGoalPosition, 2, goal).ok());
  latch.request();
  EXPECT_TRUE(latch.read(1, ax18a::kPresentPosition, 2).ok());
  EXPECT_TRUE(latch.ping(1).ok());
  EXPECT_TRUE(latch.write(1, ax18a::kTorqueEnable, std::span(&off, 1)).ok());
  EXPECT_EQ(latch.write(1, ax18a::kTorqueEnable, std::span(&on, 1)).error().code, ErrorCode::kRefused);
  const std::uint8_t limit[2] = {0, 0};  // CW/CCW limits 0: wheel mode, a servo that spins
  EXPECT_FALSE(latch.write(1, ax18a::kCcwAngleLimit, limit).ok());
  EXPECT_FALSE(latch.write(1, ax18a::kTorqueLimit, limit).ok());
  EXPECT_FALSE(latch.regWrite(1, ax18a::kGoalPosition, limit).ok());
  EXPECT_FALSE(latch.action().ok());
  EXPECT_FALSE(latch.reset(1).ok());
  EXPECT_FALSE(latch.syncWrite(ax18a::kGoalPosition, 2, goal).ok());
  EXPECT_EQ(latch.refused(), 7u);
  latch.release();
  EXPECT_TRUE(latch.syncWrite(ax18a::kGoalPosition, 2, goal).ok());
}

TEST(StopLatch, NoGoalAfterTheHoldOnTheSimulatedBus) {
  time::SystemClock clock;
  SimulatedServoBus bus(clock, rigIds());
  Wire wire;
  wire.tap(bus.servos());
  Arm arm(bus, model(), simRig(), clock);
  ASSERT_TRUE(arm.connect().ok());
  const int n = iterations("SABCI_STOP_ITERATIONS", 10000);
  const Tally t = hammer(arm, wire, n, 100);
  EXPECT_EQ(t.iterations, n);
  // the test is only worth something if the stop often came between a move's check and its write
  EXPECT_GT(t.iterations_with_a_race_window, 0);
  std::printf("simulated bus: %d iterations, %d moves before the stops, %d stopped between a move's check and its write\n", t.iterations,
              t.moves_before_stop, t.iterations_with_a_race_window);
}

TEST(StopLatch, NoGoalAfterTheHoldOnASerialLine) {
  time::SystemClock clock;
  SimulatedServoChain chain(clock, rigIds());
  Wire wire;
  wire.tap(chain);
  auto server = PtyServoServer::open(chain);
  ASSERT_TRUE(server.ok());
  std::thread serving([&] { (*server)->serve(); });
  auto port = SerialPort::open((*server)->path(), 1000000);
  ASSERT_TRUE(port.ok()) << port.error().message;
  DynamixelBus bus(std::move(*port), BusTiming{std::chrono::microseconds(100000), 1});
  {
    Arm arm(bus, model(), simRig(), clock);
    ASSERT_TRUE(arm.connect().ok());
    const int n = iterations("SABCI_STOP_ITERATIONS_PTY", 2000);
    const Tally t = hammer(arm, wire, n, 2000);
    EXPECT_EQ(t.iterations, n);
    EXPECT_GT(t.iterations_with_a_race_window, 0);
    std::printf("pty: %d iterations, %d moves before the stops, %d stopped between a move's check and its write\n", t.iterations,
                t.moves_before_stop, t.iterations_with_a_race_window);
  }
  (*server)->stop();
  serving.join();
}
