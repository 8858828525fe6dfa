#pragma once
// The run's camera with its one tracking locator (paper section 3.5: the webcam and the
// homography), shared by the goal controller (the frame of a decision, on the run's thread) and
// the device monitor (between decisions, on its own reader thread in a real-time run): one look
// at a time, so the tracker's state (the last homography) is never updated by two at once.
#include <mutex>

#include "sabci/common/result.hpp"
#include "sabci/vision/camera.hpp"
#include "sabci/vision/locator.hpp"

namespace sabci::vision {

struct Look {
  Frame frame;
  LocateResult located;
};

class Sight {
 public:
  Sight(Camera& camera, VisionSettings settings) : camera_(camera), locator_(std::move(settings)) {}
  Sight(const Sight&) = delete;
  Sight& operator=(const Sight&) = delete;

  // Grab a frame and locate the table in it (with the top view when asked). Thread-safe. A grab
  // that fails is the camera's error (the tracker is left as it was).
  Result<Look> look(bool want_top_view = false);

 private:
  std::mutex mutex_;
  Camera& camera_;
  TrackedLocator locator_;
};

}  // namespace sabci::vision
