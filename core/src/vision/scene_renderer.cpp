#include "sabci/vision/scene_renderer.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace sabci::vision {
namespace {

using Rgb = Eigen::Vector3d;

Rgb rgb(Colour c) {
  const auto v = canonicalRgb(c);
  return {double(v[0]), double(v[1]), double(v[2])};
}

// Colour of the table plane at (u, v) mm.
Rgb tableColour(double u, double v, const TableItems& items) {
  for (Colour m : kMarkers) {
    const Eigen::Vector2d c = markerCentre(m);
    if (std::abs(u - c.x()) <= kMarkerMm / 2 && std::abs(v - c.y()) <= kMarkerMm / 2) return rgb(m);
  }
  const Eigen::Vector2d p(u, v);
  if (items.red_present && (p - items.red).norm() <= kTargetRadiusMm) return rgb(Colour::kRed);
  if (items.green_present && (p - items.green).norm() <= kTargetRadiusMm) return rgb(Colour::kGreen);
  // the square is delimited by a 5 mm dark tape just outside it
  const bool in_outer = u >= -5 && u <= kSquareMm + 5 && v >= -5 && v <= kSquareMm + 5;
  const bool in_inner = u >= 0 && u <= kSquareMm && v >= 0 && v <= kSquareMm;
  if (in_outer && !in_inner) return {40, 40, 45};
  return {236, 236, 230};  // white table
}

}  // namespace

int castRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const TableItems& items, Eigen::Vector3d& hit) {
  if (items.disk_present && std::abs(d.z()) > 1e-12) {
    // top face at z = h
    const double s_top = (kDiskHeightMm - o.z()) / d.z();
    if (s_top > 0) {
      const Eigen::Vector3d p = o + s_top * d;
      if ((p.head<2>() - items.disk).norm() <= kDiskRadiusMm) {
        hit = p;
        return 1;
      }
    }
    // side wall: |(o + s d)_xy - c|² = r², 0 <= z <= h
    const Eigen::Vector2d oc = o.head<2>() - items.disk, dxy = d.head<2>();
    const double a = dxy.squaredNorm(), b = 2 * oc.dot(dxy), c = oc.squaredNorm() - kDiskRadiusMm * kDiskRadiusMm;
    const double disc = b * b - 4 * a * c;
    if (a > 1e-12 && disc >= 0) {
      const double s = (-b - std::sqrt(disc)) / (2 * a);
      const Eigen::Vector3d p = o + s * d;
      if (s > 0 && p.z() >= 0 && p.z() <= kDiskHeightMm) {
        hit = p;
        return 2;
      }
    }
  }
  const double s = -o.z() / d.z();
  hit = o + s * d;
  return 0;
}

std::vector<Eigen::Vector3d> sceneRays(const CameraModel& cam, int supersample) {
  const int w = cam.intrinsics.width, h = cam.intrinsics.height, ss = std::max(1, supersample);
  std::vector<Eigen::Vector3d> rays;
  rays.reserve(static_cast<std::size_t>(w) * h * ss * ss);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx)
          rays.push_back(cam.rayDirection(Eigen::Vector2d(x - 0.5 + (sx + 0.5) / ss, y - 0.5 + (sy + 0.5) / ss)));
  return rays;
}

cv::Mat renderScene(const CameraModel& cam, const TableItems& items, const Photometry& ph) {
  return renderScene(cam, items, ph, sceneRays(cam, ph.supersample));
}

cv::Mat renderScene(const CameraModel& cam, const TableItems& items, const Photometry& ph,
                    const std::vector<Eigen::Vector3d>& rays) {
  const int w = cam.intrinsics.width, h = cam.intrinsics.height, ss = std::max(1, ph.supersample);
  if (rays.size() != static_cast<std::size_t>(w) * h * ss * ss) return renderScene(cam, items, ph);
  cv::Mat img(h, w, CV_8UC3);
  const Eigen::Vector3d* ray = rays.data();
  const Eigen::Vector3d o = cam.centre();
  const Rgb disk_top = rgb(Colour::kBlue), disk_side = 0.55 * rgb(Colour::kBlue);
  for (int y = 0; y < h; ++y) {
    auto* row = img.ptr<cv::Vec3b>(y);
    for (int x = 0; x < w; ++x) {
      Rgb acc = Rgb::Zero();
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx) {
          const Eigen::Vector3d& d = *ray++;
          Eigen::Vector3d hit;
          const int what = d.z() < 0 ? castRay(o, d, items, hit) : -1;
          acc += what == 1   ? disk_top
                 : what == 2 ? disk_side
                 : what == 0 ? tableColour(hit.x(), hit.y(), items)
                             : Rgb(90, 90, 95);
        }
      acc /= ss * ss;
      // lighting: gain and a linear gradient over the image; white balance per channel
      const double g =
          ph.light_gain * (1 + ph.gradient.x() * (x / double(w) - 0.5) + ph.gradient.y() * (y / double(h) - 0.5));
      const double r = acc.x() * g * ph.white_balance[0], gg = acc.y() * g * ph.white_balance[1],
                   b = acc.z() * g * ph.white_balance[2];
      row[x] = cv::Vec3b(cv::saturate_cast<uchar>(b), cv::saturate_cast<uchar>(gg), cv::saturate_cast<uchar>(r));
    }
  }
  if (ph.blur_sigma_px > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), ph.blur_sigma_px);
  if (ph.noise_sigma > 0) {
    cv::RNG rng(ph.seed);
    cv::Mat noise(img.size(), CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(ph.noise_sigma));
    cv::Mat wide;
    img.convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(img, CV_8UC3);
  }
  if (ph.jpeg_quality > 0) {
    std::vector<uchar> buf;
    cv::imencode(".jpg", img, buf, {cv::IMWRITE_JPEG_QUALITY, ph.jpeg_quality});
    img = cv::imdecode(buf, cv::IMREAD_COLOR);
  }
  return img;
}

}  // namespace sabci::vision
