#pragma once
// Counting of gaps in a sample stream (the LSL source: the samples a peer never sent).
#include <cstdint>

namespace sabci::eeg {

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
