#pragma once
// A 4-ary min-heap: half the depth of a binary heap and the four children of a node side by
// side in memory, which is what makes popping a million randomly timed events fast.
#include <cstddef>
#include <utility>
#include <vector>

namespace sabci::time {

template <class T, class Less>
class QuaternaryHeap {
 public:
  bool empty() const { return v_.empty(); }
  std::size_t size() const { return v_.size(); }
  const T& top() const { return v_.front(); }

  void push(T x) {
    std::size_t i = v_.size();
    v_.push_back(std::move(x));
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (!less_(v_[i], v_[parent])) break;
      std::swap(v_[i], v_[parent]);
      i = parent;
    }
  }

  void pop() {
    v_.front() = std::move(v_.back());
    v_.pop_back();
    const std::size_t n = v_.size();
    std::size_t i = 0;
    for (;;) {
      const std::size_t first = 4 * i + 1;
      if (first >= n) break;
      std::size_t best = first;
      const std::size_t last = first + 4 < n ? first + 4 : n;
      for (std::size_t c = first + 1; c < last; ++c)
        if (less_(v_[c], v_[best])) best = c;
      if (!less_(v_[best], v_[i])) break;
      std::swap(v_[i], v_[best]);
      i = best;
    }
  }

 private:
  std::vector<T> v_;
  Less less_;
};

}  // namespace sabci::time
