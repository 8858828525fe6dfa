// locate() on arbitrary pictures: the first four bytes give width and height (up to 200 x 200),
// the rest are BGR pixels (repeated to fill), as a camera could deliver anything.
#include <opencv2/core.hpp>

#include "fuzz_target.hpp"
#include "sabci/vision/locator.hpp"

SABCI_FUZZ_TARGET(locate) {
  if (size < 5) return 0;
  const int w = 1 + (data[0] | data[1] << 8) % 200, h = 1 + (data[2] | data[3] << 8) % 200;
  cv::Mat bgr(h, w, CV_8UC3);
  const std::size_t n = size - 4;
  for (int i = 0; i < w * h * 3; ++i) bgr.data[i] = data[4 + static_cast<std::size_t>(i) % n];
  static const sabci::vision::Locator locator;
  (void)locator.locate(bgr, true);
  return 0;
}
