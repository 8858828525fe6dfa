#include "sabci/vision/colour_thresholds.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <numbers>

namespace sabci::vision {

bool HsvRange::contains(const cv::Vec3b& p) const {
  const bool hue = wraps() ? (p[0] >= h_lo || p[0] <= h_hi) : (p[0] >= h_lo && p[0] <= h_hi);
  return hue && p[1] >= s_min && p[2] >= v_min;
}

ColourThresholds ColourThresholds::defaults() {
  // Canonical hues (OpenCV units): orange 15, yellow 26, green 73, cyan 98, blue 110,
  // magenta 162, red 178. Boundaries sit halfway, red wraps.
  ColourThresholds t;
  t.ranges[Colour::kOrange] = {7, 23, 120, 70};  // overexposed orange clips towards 21
  t.ranges[Colour::kYellow] = {24, 40, 120, 90};
  t.ranges[Colour::kGreen] = {55, 88, 110, 50};
  t.ranges[Colour::kCyan] = {89, 103, 120, 80};
  t.ranges[Colour::kBlue] = {104, 128, 120, 50};
  t.ranges[Colour::kMagenta] = {150, 171, 120, 70};
  t.ranges[Colour::kRed] = {172, 7, 120, 60};
  return t;
}

HsvRange rangeFromSamples(const std::vector<cv::Vec3b>& bgr, int margin, double floor_fraction) {
  HsvRange r;
  if (bgr.empty()) return r;
  cv::Mat px(1, static_cast<int>(bgr.size()), CV_8UC3);
  for (std::size_t i = 0; i < bgr.size(); ++i) px.at<cv::Vec3b>(0, static_cast<int>(i)) = bgr[i];
  cv::Mat hsv;
  cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
  double cs = 0, sn = 0;
  int s_min = 255, v_min = 255;
  for (int i = 0; i < hsv.cols; ++i) {
    const auto p = hsv.at<cv::Vec3b>(0, i);
    const double a = p[0] * std::numbers::pi / 90.0;  // 180 hue units = full circle
    cs += std::cos(a);
    sn += std::sin(a);
    s_min = std::min<int>(s_min, p[1]);
    v_min = std::min<int>(v_min, p[2]);
  }
  const double mean = std::fmod(std::atan2(sn, cs) * 90.0 / std::numbers::pi + 180.0, 180.0);
  double spread = 0;
  for (int i = 0; i < hsv.cols; ++i) {
    double d = std::abs(hsv.at<cv::Vec3b>(0, i)[0] - mean);
    spread = std::max(spread, std::min(d, 180.0 - d));
  }
  const int half = static_cast<int>(std::ceil(spread)) + margin;
  r.h_lo = static_cast<int>(std::lround(mean)) - half;
  r.h_hi = static_cast<int>(std::lround(mean)) + half;
  if (r.h_lo < 0) r.h_lo += 180;
  if (r.h_hi > 179) r.h_hi -= 180;
  r.s_min = static_cast<int>(s_min * floor_fraction);
  r.v_min = static_cast<int>(v_min * floor_fraction);
  return r;
}

cv::Mat colourMask(const cv::Mat& hsv, const HsvRange& r) {
  cv::Mat mask;
  if (!r.wraps()) {
    cv::inRange(hsv, cv::Scalar(r.h_lo, r.s_min, r.v_min), cv::Scalar(r.h_hi, 255, 255), mask);
  } else {
    cv::Mat a, b;
    cv::inRange(hsv, cv::Scalar(r.h_lo, r.s_min, r.v_min), cv::Scalar(179, 255, 255), a);
    cv::inRange(hsv, cv::Scalar(0, r.s_min, r.v_min), cv::Scalar(r.h_hi, 255, 255), b);
    cv::bitwise_or(a, b, mask);
  }
  return mask;
}

}  // namespace sabci::vision
