#pragma once
// Bounded single-producer single-consumer ring buffer between the acquisition thread and a
// consumer. Never blocks the producer: when full, the newest sample overwrites the oldest,
// and the consumer, finding it was lapped, skips what was lost and counts it (drop-oldest).
// Each slot carries a sequence number, so a slot being overwritten while the consumer copies
// it is detected and not delivered. T must be trivially copyable.
#include <atomic>
#include <cstdint>
#include <memory>
#include <type_traits>

namespace sabci::eeg {

template <class T>
class RingBuffer {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  explicit RingBuffer(std::size_t capacity_pow2_at_least) {
    cap_ = 1;
    while (cap_ < capacity_pow2_at_least) cap_ <<= 1;
    mask_ = cap_ - 1;
    slots_ = std::make_unique<Slot[]>(cap_);
  }
  std::size_t capacity() const { return cap_; }

  // Producer thread only.
  void push(const T& v) {
    const std::uint64_t i = head_.load(std::memory_order_relaxed);
    Slot& s = slots_[i & mask_];
    s.seq.store(2 * i + 1, std::memory_order_relaxed);  // odd: being written
    std::atomic_thread_fence(std::memory_order_release);
    s.value = v;
    s.seq.store(2 * i + 2, std::memory_order_release);
    head_.store(i + 1, std::memory_order_release);
  }

  // Consumer thread only. False when empty.
  bool pop(T& out) {
    for (;;) {
      const std::uint64_t head = head_.load(std::memory_order_acquire);
      std::uint64_t tail = tail_.load(std::memory_order_relaxed);
      if (tail == head) return false;
      if (head - tail > cap_) {  // lapped: the oldest were overwritten
        lost_.fetch_add(head - cap_ - tail, std::memory_order_relaxed);
        tail = head - cap_;
        tail_.store(tail, std::memory_order_relaxed);
      }
      Slot& s = slots_[tail & mask_];
      const std::uint64_t seq1 = s.seq.load(std::memory_order_acquire);
      if (seq1 != 2 * tail + 2) continue;  // overwritten since: re-read head and skip
      out = s.value;
      std::atomic_thread_fence(std::memory_order_acquire);
      if (s.seq.load(std::memory_order_relaxed) != seq1) continue;
      tail_.store(tail + 1, std::memory_order_relaxed);
      return true;
    }
  }

  std::size_t size() const {
    const std::uint64_t h = head_.load(std::memory_order_acquire), t = tail_.load(std::memory_order_relaxed);
    return static_cast<std::size_t>(h - t > cap_ ? cap_ : h - t);
  }
  std::uint64_t pushed() const { return head_.load(std::memory_order_acquire); }
  std::uint64_t lost() const { return lost_.load(std::memory_order_relaxed); }  // dropped-oldest count

 private:
  struct Slot {
    std::atomic<std::uint64_t> seq{0};
    T value{};
  };
  std::unique_ptr<Slot[]> slots_;
  std::size_t cap_ = 0, mask_ = 0;
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  std::atomic<std::uint64_t> lost_{0};
};

// Sample indices should follow one another; a jump is a gap (a device or ring-buffer loss).
class GapDetector {
 public:
  // Returns the number of samples missing before `index` (0 if it is the next one).
  std::int64_t observe(std::int64_t index) {
    std::int64_t missing = 0;
    if (have_ && index > last_ + 1) {
      missing = index - last_ - 1;
      ++gaps_;
      missing_ += missing;
    }
    last_ = index;
    have_ = true;
    return missing;
  }
  std::uint64_t gaps() const { return gaps_; }
  std::int64_t missingSamples() const { return missing_; }

 private:
  std::int64_t last_ = 0;
  bool have_ = false;
  std::uint64_t gaps_ = 0;
  std::int64_t missing_ = 0;
};

}  // namespace sabci::eeg
