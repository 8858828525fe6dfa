#include "sabci/time/clock.hpp"

#include <stdexcept>

namespace sabci::time {

Nanos Clock::toElapsed(Nanos t) const {
  const std::int64_t z = zero_.load(std::memory_order_acquire);
  if (z > 0 && t.count() > Nanos::max().count() - z) return Nanos::max();
  return Nanos(t.count() + z);
}

void Clock::startSession() {
  zero_.store(elapsed().count(), std::memory_order_release);
  session_started_.store(true, std::memory_order_release);
}

EventId Clock::schedule(Nanos at, Callback fn) {
  at = toElapsed(at);
  std::lock_guard lock(mutex_);
  std::uint32_t slot;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
    callbacks_[slot] = std::move(fn);
  } else {
    slot = static_cast<std::uint32_t>(callbacks_.size());
    if (slot > 0xFFFFFFu) throw std::length_error("Clock: more than 16.7 million pending events");
    callbacks_.push_back(std::move(fn));
    generation_.push_back(0);
    cancelled_.push_back(false);
  }
  ++live_count_;
  const std::uint32_t gen = generation_[slot];
  queue_.push(Entry{at.count(), (seq_++ << 24) | slot});
  wake_.notify_all();
  return (static_cast<EventId>(gen) << 32) | (static_cast<EventId>(slot) + 1);
}

void Clock::release(std::uint32_t slot) {
  cancelled_[slot] = false;
  free_slots_.push_back(slot);
}

bool Clock::cancel(EventId id) {
  std::lock_guard lock(mutex_);
  const std::uint64_t low = id & 0xFFFFFFFFu;
  if (low == 0 || low > callbacks_.size()) return false;
  const auto slot = static_cast<std::uint32_t>(low - 1);
  if (generation_[slot] != static_cast<std::uint32_t>(id >> 32) || cancelled_[slot]) return false;
  ++generation_[slot];
  cancelled_[slot] = true;  // the heap entry is now stale; its slot is freed when it reaches the top
  callbacks_[slot] = nullptr;
  --live_count_;
  return true;
}

std::size_t Clock::pending() const {
  std::lock_guard lock(mutex_);
  return live_count_;
}

void Clock::interrupt() {
  std::lock_guard lock(mutex_);
  interrupted_ = true;
  wake_.notify_all();
}

void Clock::dropCancelledHead() {
  while (!queue_.empty() && !live(queue_.top())) {
    release(queue_.top().slot());
    queue_.pop();
  }
}

std::size_t Clock::runLoop(const Nanos* limit) {
  std::size_t n = 0;
  const auto self = std::this_thread::get_id();
  if (runner_.load(std::memory_order_acquire) == self) return 0;  // a nested run: see runningHere()
  struct Runner {
    std::atomic<std::thread::id>& r;
    bool mine = false;
    ~Runner() {
      if (mine) r.store(std::thread::id{}, std::memory_order_release);
    }
  } runner{runner_};
  std::thread::id none{};
  runner.mine = runner_.compare_exchange_strong(none, self, std::memory_order_acq_rel);
  std::unique_lock lock(mutex_);
  for (;;) {
    dropCancelledHead();
    if (interrupted_) {
      interrupted_ = false;  // consumed: the next run goes on
      return n;
    }
    if (queue_.empty() && limit == nullptr) return n;
    Nanos next = queue_.empty() ? *limit : Nanos(queue_.top().at);
    if (limit != nullptr && next > *limit) next = *limit;
    if (!advanceTo(next, lock)) continue;  // woken early: a new event or interrupt()
    dropCancelledHead();
    if (queue_.empty() || Nanos(queue_.top().at) > next) {
      if (limit != nullptr && next >= *limit) return n;
      continue;
    }
    const std::uint32_t slot = queue_.top().slot();
    queue_.pop();
    Callback fn = std::move(callbacks_[slot]);
    ++generation_[slot];
    --live_count_;
    release(slot);
    lock.unlock();
    fn();
    ++n;
    lock.lock();
    ++events_run_;
  }
}

std::size_t Clock::runUntil(Nanos t) {
  const Nanos limit = toElapsed(t);
  return runLoop(&limit);
}
std::size_t Clock::runAll() { return runLoop(nullptr); }

Nanos VirtualClock::elapsed() const { return Nanos(now_ns_.load(std::memory_order_acquire)); }

bool VirtualClock::advanceTo(Nanos t, std::unique_lock<std::mutex>&) {
  if (t.count() > now_ns_.load(std::memory_order_relaxed)) now_ns_.store(t.count(), std::memory_order_release);
  return true;
}

SystemClock::SystemClock(double rate) : start_(std::chrono::steady_clock::now()), rate_(rate > 0 ? rate : 1.0) {}

Nanos SystemClock::elapsed() const {
  const auto wall = std::chrono::duration_cast<Nanos>(std::chrono::steady_clock::now() - start_);
  if (rate_ == 1.0) return wall;
  return Nanos(static_cast<std::int64_t>(static_cast<double>(wall.count()) * rate_));
}

bool SystemClock::advanceTo(Nanos t, std::unique_lock<std::mutex>& lock) {
  const auto wall_t = rate_ == 1.0 ? t : Nanos(static_cast<std::int64_t>(static_cast<double>(t.count()) / rate_ + 0.5));
  const auto deadline = start_ + wall_t;
  if (std::chrono::steady_clock::now() >= deadline) return true;
  wake_.wait_until(lock, deadline);
  return std::chrono::steady_clock::now() >= deadline;
}

}  // namespace sabci::time
