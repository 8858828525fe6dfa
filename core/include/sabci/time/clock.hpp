#pragma once
// All protocol timing goes through a Clock: a discrete-event scheduler whose time either
// jumps (VirtualClock: simulation and tests, as fast as the CPU allows, deterministic) or
// follows the wall clock (SystemClock: real sessions on real devices).
//
// Events scheduled for the same instant run in the order they were scheduled. Callbacks
// run on the thread that calls runUntil()/runAll() and may schedule or cancel events; a
// callback may not run the clock itself (a nested run returns at once, see runningHere()).
//
// Session time is this clock's time: a run marks session zero with startSession() when its
// EEG starts, and from then on every stamp taken from now() (events, arm commands, action
// reports, device snapshots, vision frames) is seconds since session zero, with no shift
// applied anywhere else (docs/architecture.md, "Time").
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "sabci/time/event_heap.hpp"

namespace sabci::time {

using Nanos = std::chrono::nanoseconds;
using EventId = std::uint64_t;
using Callback = std::function<void()>;

// Saturating: NaN is 0, beyond ±9e9 s (286 years) the largest time either way, never an undefined cast.
constexpr Nanos fromSeconds(double s) {
  if (s != s) return Nanos(0);
  if (s > 9e9) return Nanos::max();
  if (s < -9e9) return Nanos::min();
  return Nanos(static_cast<std::int64_t>(s * 1e9 + (s >= 0 ? 0.5 : -0.5)));
}
constexpr double toSeconds(Nanos t) { return static_cast<double>(t.count()) / 1e9; }  // correctly rounded

class Clock {
 public:
  virtual ~Clock() = default;
  Clock() = default;
  Clock(const Clock&) = delete;
  Clock& operator=(const Clock&) = delete;

  // Time since this clock's zero: its construction, or the last startSession().
  Nanos now() const { return elapsed() - Nanos(zero_.load(std::memory_order_acquire)); }
  double nowSeconds() const { return toSeconds(now()); }
  // Session zero is now: from here now() reads 0 and counts on. A pending event keeps its
  // moment (its time as now() reads it drops by the shift). A stamp taken before reads as the
  // old frame's: the run marks it before anything of the session is stamped, and a holder of
  // older stamps (the arm's latest positions) treats a stamp from the future as stale.
  void startSession();
  bool sessionStarted() const { return session_started_.load(std::memory_order_acquire); }

  // Thread-safe. An event scheduled in the past runs at the next run call, in order.
  EventId schedule(Nanos at, Callback fn);
  EventId scheduleIn(Nanos delay, Callback fn) { return schedule(now() + delay, std::move(fn)); }
  bool cancel(EventId id);  // false if it already ran or never existed

  // Run every event due at or before t, in time order, then leave the clock at t.
  // Returns the number of events run. Returns early (clock not advanced past the
  // last event run) when interrupt() is called; an interrupt() made while no run is going
  // on ends the next run at once.
  std::size_t runUntil(Nanos t);
  // Run until no event is left (or interrupt()).
  std::size_t runAll();
  void interrupt();  // thread-safe; also wakes a SystemClock that is waiting

  // True on the thread that is running this clock (inside one of its events): a wait that
  // would run the clock from there refuses instead (robot::waitUntilReached).
  bool runningHere() const { return runner_.load(std::memory_order_acquire) == std::this_thread::get_id(); }

  std::size_t pending() const;
  bool empty() const { return pending() == 0; }
  std::uint64_t eventsRun() const { return events_run_; }

 protected:
  // Time since construction; never moves back. now() is this less the session's zero.
  virtual Nanos elapsed() const = 0;
  // Advance to elapsed time t (VirtualClock: jump; SystemClock: sleep, releasing the lock).
  // Returns false if woken before t (a new event or interrupt()); the caller re-evaluates.
  virtual bool advanceTo(Nanos t, std::unique_lock<std::mutex>& lock) = 0;
  std::condition_variable wake_;

 private:
  // The heap holds small entries; callbacks live in reusable slots. An EventId packs the
  // slot and its generation, so a stale id (event already run or cancelled) is recognised.
  // 16 bytes, so a node's four children share one cache line: the time, then the schedule
  // order (upper 40 bits) and the slot (lower 24 bits). A slot is owned by its heap entry
  // until that entry is popped, so no generation is needed here.
  struct Entry {
    std::int64_t at;
    std::uint64_t order_slot;
    std::uint32_t slot() const { return static_cast<std::uint32_t>(order_slot & 0xFFFFFFu); }
  };
  struct Earlier {
    bool operator()(const Entry& a, const Entry& b) const {
      return a.at != b.at ? a.at < b.at : a.order_slot < b.order_slot;
    }
  };
  std::size_t runLoop(const Nanos* limit);  // limit: elapsed time
  Nanos toElapsed(Nanos t) const;           // now()'s frame to elapsed(), saturating
  void dropCancelledHead();  // lock held
  void release(std::uint32_t slot);
  bool live(const Entry& e) const { return !cancelled_[e.slot()]; }

  mutable std::mutex mutex_;
  QuaternaryHeap<Entry, Earlier> queue_;
  std::vector<Callback> callbacks_;        // by slot
  std::vector<std::uint32_t> generation_;  // by slot; bumped when its event runs or is cancelled
  std::vector<bool> cancelled_;            // by slot; until its heap entry is popped
  std::vector<std::uint32_t> free_slots_;
  std::size_t live_count_ = 0;
  std::uint64_t seq_ = 0;
  std::uint64_t events_run_ = 0;
  bool interrupted_ = false;
  std::atomic<std::int64_t> zero_{0};  // elapsed() at session zero
  std::atomic<bool> session_started_{false};
  std::atomic<std::thread::id> runner_{};
};

// Discrete-event time: now() only moves when events run.
class VirtualClock final : public Clock {
 protected:
  Nanos elapsed() const override;
  bool advanceTo(Nanos t, std::unique_lock<std::mutex>& lock) override;

 private:
  std::atomic<std::int64_t> now_ns_{0};
};

// Wall-clock time (steady), measured from construction. runUntil() sleeps between events.
// `rate` > 1 runs the clock that many times faster than the wall clock (rehearsals on the
// simulated rig that stay watchable); real sessions use 1.
class SystemClock final : public Clock {
 public:
  explicit SystemClock(double rate = 1.0);
  double rate() const { return rate_; }

 protected:
  Nanos elapsed() const override;
  bool advanceTo(Nanos t, std::unique_lock<std::mutex>& lock) override;

 private:
  std::chrono::steady_clock::time_point start_;
  double rate_ = 1.0;
};

}  // namespace sabci::time
