// The simulated AX-18A: control table defaults, speed-limited motion, limits, faults.
#include <gtest/gtest.h>

#include "sabci/robot/ax18a.hpp"
#include "sabci/robot/simulated_servo_bus.hpp"

using namespace sabci;
using namespace sabci::robot;
using namespace std::chrono_literals;
namespace p1 = protocol1;

TEST(SimulatedServos, AnswerLikeAnAx18a) {
  time::VirtualClock clock;
  SimulatedServoBus bus(clock, {1, 2, 3});
  const auto pong = bus.ping(2);
  ASSERT_TRUE(pong.ok());
  EXPECT_EQ(pong->error, 0);
  const auto model = bus.read(2, ax18a::kModelNumberAddr, 2);
  ASSERT_TRUE(model.ok());
  EXPECT_EQ(p1::word(model->params), 18);
  EXPECT_FALSE(bus.ping(9).ok());  // nobody there: timeout after the retries
  EXPECT_EQ(bus.counters().timeouts, 3u);
  const std::uint8_t bad[] = {0x00, 0x05};  // goal 1280 > 1023
  const auto r = bus.write(1, ax18a::kGoalPosition, bad);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->error, p1::kRangeError);
}

TEST(SimulatedServos, MotionIsLimitedByTheMovingSpeed) {
  time::VirtualClock clock;
  SimulatedServoBus bus(clock, {1});
  p1::Bytes d;
  p1::putWord(d, 812);  // +300 ticks
  p1::putWord(d, 100);  // 100 units = 11.1 rpm = 66.6 °/s = 227.3 ticks/s
  ASSERT_TRUE(bus.syncWrite(ax18a::kGoalPosition, 4, {{1, d}}).ok());
  clock.runUntil(clock.now() + 1s);
  const auto pos = bus.read(1, ax18a::kPresentPosition, 2);
  EXPECT_NEAR(p1::word(pos->params), 512 + 227, 2);
  const auto moving = bus.read(1, ax18a::kMoving, 1);
  EXPECT_EQ(moving->params[0], 1);
  clock.runUntil(clock.now() + 1s);
  EXPECT_EQ(p1::word(bus.read(1, ax18a::kPresentPosition, 2)->params), 812);
  EXPECT_EQ(bus.read(1, ax18a::kMoving, 1)->params[0], 0);
}

TEST(SimulatedServos, OverloadShutsDownUntilTheTorqueLimitIsRewritten) {
  time::VirtualClock clock;
  SimulatedServoBus bus(clock, {3});
  bus.servos().setFault(3, ServoFault::kOverload);
  const auto pong = bus.ping(3);
  EXPECT_EQ(pong->error & p1::kOverloadError, p1::kOverloadError);
  EXPECT_EQ(p1::word(bus.read(3, ax18a::kTorqueLimit, 2)->params), 0);  // alarm shutdown
  EXPECT_EQ(bus.read(3, ax18a::kTorqueEnable, 1)->params[0], 0);
  const auto max = bus.read(3, ax18a::kMaxTorque, 2);
  ASSERT_TRUE(bus.write(3, ax18a::kTorqueLimit, max->params).ok());
  EXPECT_EQ(bus.ping(3)->error, 0);
}

TEST(SimulatedServos, SilenceAndCorruptRepliesAreCountedNotCrashed) {
  time::VirtualClock clock;
  SimulatedServoBus bus(clock, {1, 2});
  bus.servos().setFault(1, ServoFault::kSilent);
  bus.servos().setFault(2, ServoFault::kCorruptChecksum);
  const auto a = bus.ping(1);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.error().code, ErrorCode::kTimeout);
  EXPECT_NE(a.error().message.find("servo 1: no reply"), std::string::npos) << a.error().message;
  const auto b = bus.ping(2);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().code, ErrorCode::kProtocol);
  EXPECT_NE(b.error().message.find("servo 2: corrupt reply"), std::string::npos) << b.error().message;
  EXPECT_EQ(bus.counters().checksum_errors, 3u);
  EXPECT_EQ(bus.counters().retries, 4u);
}
