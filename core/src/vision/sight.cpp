#include "sabci/vision/sight.hpp"

namespace sabci::vision {

Result<Look> Sight::look(bool want_top_view) {
  std::lock_guard lock(mutex_);
  auto frame = camera_.grab();
  if (!frame) return frame.error();
  Look l;
  l.located = locator_.update(frame->bgr, want_top_view);
  l.frame = std::move(*frame);
  return l;
}

}  // namespace sabci::vision
