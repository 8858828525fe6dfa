#pragma once
// A pinhole camera with Brown-Conrady lens distortion (OpenCV's model: k1, k2, p1, p2, k3)
// posed over the table: world = table frame (mm, z up).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>

#include "sabci/common/result.hpp"

namespace sabci::vision {

struct Intrinsics {
  int width = 640, height = 480;
  double fx = 560, fy = 560, cx = 319.5, cy = 239.5;
  double k1 = -0.12, k2 = 0.03, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  Eigen::Matrix3d K() const;
  bool hasDistortion() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0; }
};

struct CameraModel {
  Intrinsics intrinsics;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // world -> camera
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre() const { return -R.transpose() * t; }
  // Pixel of a world point (with distortion); nullopt behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& world) const;
  // Normalised, undistorted image coordinates of a pixel (iterative inverse of the distortion).
  Eigen::Vector2d undistortNormalised(const Eigen::Vector2d& pixel) const;
  // The world-space ray through a pixel: origin (the camera centre) and unit direction.
  Eigen::Vector3d rayDirection(const Eigen::Vector2d& pixel) const;
  // A camera at `centre` looking at `target`, the image's up towards `up_hint`.
  static CameraModel lookAt(const Intrinsics& in, const Eigen::Vector3d& centre, const Eigen::Vector3d& target,
                            const Eigen::Vector3d& up_hint, double roll_deg = 0.0);
  // Looking at the square's centre from `distance_mm`, tilted `tilt_deg` from vertical towards
  // the azimuth `azimuth_deg` (0: from the far side, v < 0, facing the robot).
  static CameraModel orbit(const Intrinsics& in, double tilt_deg, double azimuth_deg, double distance_mm,
                           double roll_deg = 0.0);
  // Named presets: "overhead", "paper" (a high angle from the far side), "tilt45", "side".
  static std::optional<CameraModel> preset(const std::string& name);
};

// A calibration file (OpenCV FileStorage YAML: camera_matrix, distortion_coefficients,
// image_width, image_height) -> intrinsics. Throws LoadError.
Intrinsics loadCalibration(const std::filesystem::path& file);

}  // namespace sabci::vision
