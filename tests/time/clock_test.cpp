#include "sabci/time/clock.hpp"

#include <gtest/gtest.h>

#include <random>
#include <thread>

using namespace sabci::time;
using namespace std::chrono_literals;

TEST(VirtualClock, RunsEventsInTimeOrderAndTiesInScheduleOrder) {
  VirtualClock clock;
  std::vector<int> order;
  clock.schedule(30ms, [&] { order.push_back(3); });
  clock.schedule(10ms, [&] { order.push_back(1); });
  clock.schedule(20ms, [&] { order.push_back(2); });
  clock.schedule(20ms, [&] { order.push_back(22); });
  EXPECT_EQ(clock.runAll(), 4u);
  EXPECT_EQ(order, (std::vector<int>{1, 2, 22, 3}));
  EXPECT_EQ(clock.now(), 30ms);
}

TEST(VirtualClock, RunUntilStopsAtTheLimitAndAdvancesTime) {
  VirtualClock clock;
  int ran = 0;
  clock.schedule(1s, [&] { ++ran; });
  clock.schedule(3s, [&] { ++ran; });
  EXPECT_EQ(clock.runUntil(2s), 1u);
  EXPECT_EQ(ran, 1);
  EXPECT_EQ(clock.now(), 2s);
  EXPECT_EQ(clock.pending(), 1u);
  EXPECT_EQ(clock.runUntil(5s), 1u);
  EXPECT_EQ(clock.now(), 5s);
}

TEST(VirtualClock, CallbacksScheduleAndCancel) {
  VirtualClock clock;
  std::vector<double> times;
  std::function<void()> tick = [&] {
    times.push_back(clock.nowSeconds());
    if (times.size() < 5) clock.scheduleIn(250ms, tick);
  };
  clock.schedule(0ns, tick);
  const EventId doomed = clock.schedule(500ms, [&] { times.push_back(-1); });
  EXPECT_TRUE(clock.cancel(doomed));
  EXPECT_FALSE(clock.cancel(doomed));
  clock.runAll();
  EXPECT_EQ(times, (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  EXPECT_TRUE(clock.empty());
}

TEST(VirtualClock, SameSeedSameOrder) {
  auto run = [](unsigned seed) {
    VirtualClock clock;
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> t(0, 1000);
    std::vector<int> order;
    for (int i = 0; i < 5000; ++i) clock.schedule(Nanos(t(rng)), [&order, i] { order.push_back(i); });
    clock.runAll();
    return order;
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(run(42), run(43));
}

TEST(SystemClock, SleepsUntilEventsAndCanBeInterrupted) {
  SystemClock clock;
  Nanos fired{};
  clock.scheduleIn(30ms, [&] { fired = clock.now(); });
  clock.runAll();
  EXPECT_GE(fired, 30ms);
  // interrupt() from another thread ends a wait for a far-away event
  clock.scheduleIn(60s, [] {});
  std::thread stopper([&] {
    std::this_thread::sleep_for(20ms);
    clock.interrupt();
  });
  const auto t0 = std::chrono::steady_clock::now();
  clock.runUntil(clock.now() + 60s);
  stopper.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 10s);
  EXPECT_EQ(clock.pending(), 1u);
}

TEST(SystemClock, ARateRunsTheClockFasterThanTheWallNeverEarly) {
  SystemClock clock(10.0);
  EXPECT_DOUBLE_EQ(clock.rate(), 10.0);
  Nanos fired{};
  const auto t0 = std::chrono::steady_clock::now();
  clock.scheduleIn(1s, [&] { fired = clock.now(); });
  clock.runAll();
  const auto wall = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(fired, 1s);    // never before its clock time
  EXPECT_GE(wall, 99ms);   // 1 s of clock is 100 ms of wall at 10 x
  EXPECT_LT(wall, 900ms);  // and clearly less than the second it takes at 1 x
}

TEST(VirtualClock, SessionZeroMovesNowAndKeepsEveryPendingEventsMoment) {
  VirtualClock clock;
  std::vector<Nanos> fired;
  clock.schedule(5s, [&] { fired.push_back(clock.now()); });  // due 5 s after construction
  clock.runUntil(2s);
  EXPECT_FALSE(clock.sessionStarted());
  clock.startSession();  // session zero at 2 s after construction
  EXPECT_TRUE(clock.sessionStarted());
  EXPECT_EQ(clock.now(), 0s);
  clock.schedule(1s, [&] { fired.push_back(clock.now()); });  // session time 1 s
  clock.runUntil(10s);
  ASSERT_EQ(fired.size(), 2u);
  EXPECT_EQ(fired[0], 1s);  // session time 1 s is 3 s after construction: before the 5 s event
  EXPECT_EQ(fired[1], 3s);  // the 5 s event kept its moment: session time 3 s
  EXPECT_EQ(clock.now(), 10s);
  clock.runUntil(Nanos::max());  // saturates: no overflow past the session's shift
  EXPECT_EQ(clock.now(), Nanos::max() - 2s);
}

TEST(VirtualClock, AnEventThatRunsTheClockAgainReturnsAtOnceAndIsToldItIsInside) {
  VirtualClock clock;
  bool inside = false, later_ran = false;
  std::size_t nested = 99;
  clock.schedule(1s, [&] {
    inside = clock.runningHere();
    nested = clock.runUntil(clock.now() + 10s);  // would run the 5 s event inside this one
  });
  clock.schedule(5s, [&] { later_ran = true; });
  EXPECT_FALSE(clock.runningHere());
  clock.runUntil(2s);
  EXPECT_TRUE(inside);
  EXPECT_EQ(nested, 0u);
  EXPECT_FALSE(later_ran);
  EXPECT_EQ(clock.now(), 2s);
  // another thread is not inside
  bool other = true;
  clock.schedule(3s, [&] { std::thread([&] { other = clock.runningHere(); }).join(); });
  clock.runAll();
  EXPECT_FALSE(other);
  EXPECT_TRUE(later_ran);
}
