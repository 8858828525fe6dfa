#include "sabci/time/clock.hpp"

namespace sabci::time {

EventId Clock::schedule(Nanos at, Callback fn) {
  std::lock_guard lock(mutex_);
  const std::uint64_t seq = seq_++;
  const EventId id = seq + 1;
  queue_.push(Event{at, seq, id, std::move(fn)});
  live_.insert(id);
  wake_.notify_all();
  return id;
}

bool Clock::cancel(EventId id) {
  std::lock_guard lock(mutex_);
  return live_.erase(id) != 0;
}

std::size_t Clock::pending() const {
  std::lock_guard lock(mutex_);
  return live_.size();
}

void Clock::interrupt() {
  std::lock_guard lock(mutex_);
  interrupted_ = true;
  wake_.notify_all();
}

void Clock::dropCancelledHead() {
  while (!queue_.empty() && live_.count(queue_.top().id) == 0) queue_.pop();
}

std::size_t Clock::runLoop(const Nanos* limit) {
  std::size_t n = 0;
  std::unique_lock lock(mutex_);
  for (;;) {
    dropCancelledHead();
    if (interrupted_) {
      interrupted_ = false;  // consumed: the next run goes on
      return n;
    }
    if (queue_.empty() && limit == nullptr) return n;
    Nanos next = queue_.empty() ? *limit : queue_.top().at;
    if (limit != nullptr && next > *limit) next = *limit;
    if (!advanceTo(next, lock)) continue;  // woken early: a new event or interrupt()
    dropCancelledHead();
    if (queue_.empty() || queue_.top().at > next) {
      if (limit != nullptr && next >= *limit) return n;
      continue;
    }
    // priority_queue::top is const; the event is moved out right before pop.
    Event ev = std::move(const_cast<Event&>(queue_.top()));
    queue_.pop();
    live_.erase(ev.id);
    lock.unlock();
    ev.fn();
    ++n;
    lock.lock();
    ++events_run_;
  }
}

std::size_t Clock::runUntil(Nanos t) { return runLoop(&t); }
std::size_t Clock::runAll() { return runLoop(nullptr); }

Nanos VirtualClock::now() const { return Nanos(now_ns_.load(std::memory_order_acquire)); }

bool VirtualClock::advanceTo(Nanos t, std::unique_lock<std::mutex>&) {
  if (t.count() > now_ns_.load(std::memory_order_relaxed)) now_ns_.store(t.count(), std::memory_order_release);
  return true;
}

SystemClock::SystemClock() : start_(std::chrono::steady_clock::now()) {}

Nanos SystemClock::now() const {
  return std::chrono::duration_cast<Nanos>(std::chrono::steady_clock::now() - start_);
}

bool SystemClock::advanceTo(Nanos t, std::unique_lock<std::mutex>& lock) {
  const auto deadline = start_ + t;
  if (std::chrono::steady_clock::now() >= deadline) return true;
  wake_.wait_until(lock, deadline);
  return std::chrono::steady_clock::now() >= deadline;
}

}  // namespace sabci::time
