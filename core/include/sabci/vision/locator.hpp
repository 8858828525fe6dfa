#pragma once
// Artificial vision (paper section 2.3): markers by colour segmentation, the homography from
// all 16 marker corners (its residual reported), the 400 x 400 px top view (1 px = 1 mm), the
// disk and targets found in the top view, and their positions in the robot frame. Beyond the
// paper: lens undistortion from a calibration, the disk's 6 mm height corrected for (its blob
// in the top view is displaced away from the camera), targets found even with the disk on them,
// and failures as states that name what is missing.
#include <array>
#include <map>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "sabci/vision/camera_model.hpp"
#include "sabci/vision/colour_thresholds.hpp"

namespace sabci::vision {

struct VisionSettings {
  ColourThresholds thresholds = ColourThresholds::defaults();
  std::optional<Intrinsics> calibration;  // undistortion and the disk's parallax; none: a 60° guess
  double min_marker_area_px = 20.0;
  bool correct_disk_height = true;
  // White balance and exposure from the table before classification (issue 19): webcams drift.
  bool white_balance = true;
};

// The table is white and most of the picture: the bright, nearly neutral pixels are its. Gains
// per channel (B, G, R) that make their medians equal (at their mean: the balance changes, not
// the exposure), each within [0.4, 3]; {1, 1, 1} when too few such pixels are seen.
std::array<double, 3> tableWhiteBalance(const cv::Mat& bgr);
cv::Mat applyGains(const cv::Mat& bgr, const std::array<double, 3>& gains);

struct MarkerDetection {
  Eigen::Vector2d centroid_px;
  std::array<Eigen::Vector2d, 4> corners_px;  // matched to markerCorners() order
  double area_px = 0;
};

struct ItemDetection {
  bool found = false;
  Eigen::Vector2d table_mm = Eigen::Vector2d::Zero();
  Eigen::Vector2d robot_mm = Eigen::Vector2d::Zero();  // x = u - 200, y = 400 - v
  double area_mm2 = 0;
  std::string problem;  // when not found
};

struct LocateResult {
  bool ok = false;
  std::string error;  // e.g. "marker cyan not found" (markers are needed for everything else)
  std::map<Colour, MarkerDetection> markers;
  Eigen::Matrix3d homography = Eigen::Matrix3d::Identity();  // undistorted image px -> table mm
  double reprojection_error_px = 0;  // RMS over the 16 corners
  bool stale = false;                // live use: the homography of an earlier frame
  ItemDetection disk, red, green;
  std::string left_target, right_target;  // "red"/"green" by smaller / greater robot x
  cv::Mat top_view;                        // 400 x 400, when asked for (white-balanced)
  std::array<double, 3> white_balance{1.0, 1.0, 1.0};  // the gains applied (B, G, R)
  bool markers_by_relative_hue = false;  // the fixed thresholds failed; the markers' relative hues told them apart
  bool markers_by_layout = false;        // ... and so did the hues: four squares placed by the known layout
};

class Locator {
 public:
  explicit Locator(VisionSettings settings = {});
  LocateResult locate(const cv::Mat& bgr, bool want_top_view = false) const;
  // Items with a homography already known (live use when markers are covered).
  void locateItems(const cv::Mat& bgr, const cv::Mat& labels, LocateResult& r, bool want_top_view) const;
  // The colour classes of an image as locate() sees it (white-balanced when the settings say so).
  cv::Mat labelImage(const cv::Mat& bgr) const;
  cv::Mat balanced(const cv::Mat& bgr) const;
  // Items with a homography already known (live use when markers are covered).
  const VisionSettings& settings() const { return settings_; }
  // Pixel -> undistorted pixel (identity without a calibration).
  std::vector<cv::Point2d> undistortPoints(const std::vector<cv::Point2d>& px) const;

 private:
  cv::Mat labels(const cv::Mat& bgr) const;  // one pass: the colour class of every pixel
  VisionSettings settings_;
  Intrinsics intrinsics_;  // the calibration, or a guess
  cv::Mat K_, dist_;
  std::vector<std::uint8_t> lut_;  // 6 bits per BGR channel -> colour class + 1 (0: none)
};

// Live use: keeps the last good homography when markers drop out, and flags it stale.
class TrackedLocator {
 public:
  explicit TrackedLocator(VisionSettings s = {}) : locator_(std::move(s)) {}
  LocateResult update(const cv::Mat& bgr, bool want_top_view = false);
  bool hasHomography() const { return have_; }

 private:
  Locator locator_;
  bool have_ = false;
  LocateResult last_;
};

// Camera pose from a table->image homography and intrinsics (H ~ K [r1 r2 t]).
struct CameraPose {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  Eigen::Vector3d centre() const { return -R.transpose() * t; }
};
CameraPose poseFromHomography(const Eigen::Matrix3d& table_to_image, const Eigen::Matrix3d& K);

}  // namespace sabci::vision
