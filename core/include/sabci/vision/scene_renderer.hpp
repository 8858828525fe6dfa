#pragma once
#include <vector>
// The simulated camera's renderer: the white table, the delimited 400 x 400 mm square, the four
// markers, the two target stickers and the 6 mm high disk (a real cylinder: its top and side
// wall), ray-cast through a camera with lens distortion, then the photometry of a cheap webcam:
// lighting gain and gradient, white-balance shift, sensor noise, blur, JPEG artefacts.
#include <opencv2/core.hpp>

#include "sabci/vision/camera_model.hpp"
#include "sabci/vision/table_scene.hpp"

namespace sabci::vision {

struct Photometry {
  double light_gain = 1.0;                             // overall brightness (0.6 .. 1.4 is "±40 %")
  Eigen::Vector2d gradient{0.0, 0.0};                  // relative brightness change across the image width / height
  std::array<double, 3> white_balance{1.0, 1.0, 1.0};  // R, G, B gains
  double noise_sigma = 2.0;                            // sensor noise, 8-bit levels
  double blur_sigma_px = 0.6;
  int jpeg_quality = 85;  // 0: no compression
  std::uint64_t seed = 1;
  int supersample = 2;  // per axis
};

cv::Mat renderScene(const CameraModel& camera, const TableItems& items, const Photometry& photometry = {});

// The ray of every (sub)pixel of a camera, in render order: the lens model is the costly part of
// a frame and does not change while the camera stays, so a simulated camera computes it once.
std::vector<Eigen::Vector3d> sceneRays(const CameraModel& camera, int supersample);
// The same image as renderScene, from rays sceneRays(camera, photometry.supersample) gave.
cv::Mat renderScene(const CameraModel& camera, const TableItems& items, const Photometry& photometry,
                    const std::vector<Eigen::Vector3d>& rays);

// Which surface a camera ray hits first (for the renderer and for the disk's parallax model):
// 0 nothing in particular (table), 1 the disk's top, 2 its side wall. `hit` is the world point.
int castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const TableItems& items, Eigen::Vector3d& hit);

}  // namespace sabci::vision
