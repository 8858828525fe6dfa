#pragma once
// HSV thresholds per colour (OpenCV's scale: H 0..179, S and V 0..255). A hue range with
// h_lo > h_hi wraps around 0 (red). Defaults work for the canonical print colours across
// ±40 % lighting and a white-balance shift; rigs may override them, and the calibration dialog
// computes them from clicked pixels.
#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "sabci/vision/table_scene.hpp"

namespace sabci::vision {

struct HsvRange {
  int h_lo = 0, h_hi = 179;
  int s_min = 0, v_min = 0;
  bool wraps() const { return h_lo > h_hi; }
  bool contains(const cv::Vec3b& hsv) const;
};

struct ColourThresholds {
  std::map<Colour, HsvRange> ranges;
  static ColourThresholds defaults();
  const HsvRange& operator[](Colour c) const { return ranges.at(c); }
};

// Thresholds from sample pixels (BGR) of one colour: the hue span of the samples (around their
// circular mean, so red across 0 works) widened by `hue_margin`, and S and V floors at
// `floor_fraction` of the darkest/palest sample.
HsvRange rangeFromSamples(const std::vector<cv::Vec3b>& bgr_samples, int hue_margin = 6, double floor_fraction = 0.6);

// The binary mask of a colour.
cv::Mat colourMask(const cv::Mat& hsv, const HsvRange& range);

}  // namespace sabci::vision
