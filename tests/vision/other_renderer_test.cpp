// Issue 19, item 5, as a new user would try it: scenes that sabci's renderer did not make. This
// file draws the table its own way (a top-view canvas at 2 px/mm with colours chosen here, warped
// into the image by a random perspective with OpenCV), then applies what a webcam does: a
// lighting gradient, a colour cast of up to ±20 % per channel, an exposure change, noise, blur
// and JPEG. Every scene must be located, the disk within a few millimetres.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "sabci/vision/locator.hpp"
#include "sabci/vision/table_scene.hpp"

using namespace sabci::vision;
using Eigen::Vector2d;

namespace {

constexpr double kPx = 2.0, kMargin = 120.0;  // canvas px per mm; mm of floor around the table

cv::Point2f canvas(const Vector2d& mm) {
  return {static_cast<float>((mm.x() + kMargin) * kPx), static_cast<float>((mm.y() + kMargin) * kPx)};
}

struct Scene {
  cv::Mat bgr;
  Vector2d disk, red, green;
};

// The paper's table (section 2.3): white 400 x 400 mm field, 30 mm markers at the corners (cyan,
// orange, magenta, yellow), a blue disk of 13 mm radius, red and green stickers of 42 mm radius.
Scene drawScene(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(70, 330), unit(0, 1);
  Scene s;
  do {
    s.red = {u(rng), u(rng)};
    s.green = {u(rng), u(rng)};
  } while ((s.red - s.green).norm() < 2 * 42 + 10);
  do {
    s.disk = {u(rng), u(rng)};
  } while ((s.disk - s.red).norm() < 42 + 13 + 4 || (s.disk - s.green).norm() < 42 + 13 + 4);
  const int side = static_cast<int>((400 + 2 * kMargin) * kPx);
  cv::Mat top(side, side, CV_8UC3, cv::Scalar(70, 95, 120));  // a wooden floor (BGR)
  // the white table around the delimited square (the paper: the square is drawn on the table),
  // its edge 60 mm out, a thin pencil line along the square
  cv::rectangle(top, canvas({-60, -60}), canvas({460, 460}), cv::Scalar(228, 233, 236), cv::FILLED);  // off-white
  cv::rectangle(top, canvas({0, 0}), canvas({400, 400}), cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
  const std::pair<Vector2d, cv::Scalar> markers[] = {{{15, 15}, cv::Scalar(235, 175, 0)},     // cyan
                                                     {{385, 15}, cv::Scalar(0, 125, 250)},    // orange
                                                     {{15, 385}, cv::Scalar(130, 0, 225)},    // magenta
                                                     {{385, 385}, cv::Scalar(0, 215, 250)}};  // yellow
  for (const auto& [c, colour] : markers)
    cv::rectangle(top, canvas(c - Vector2d(15, 15)), canvas(c + Vector2d(15, 15)), colour, cv::FILLED, cv::LINE_AA);
  cv::circle(top, canvas(s.red), static_cast<int>(42 * kPx), cv::Scalar(45, 35, 215), cv::FILLED, cv::LINE_AA);
  cv::circle(top, canvas(s.green), static_cast<int>(42 * kPx), cv::Scalar(75, 160, 0), cv::FILLED, cv::LINE_AA);
  cv::circle(top, canvas(s.disk), static_cast<int>(13 * kPx), cv::Scalar(190, 70, 25), cv::FILLED, cv::LINE_AA);

  // the camera: the table's corners where a webcam above one end would see them, rotated and
  // foreshortened (the far edge 55-100 % of the near one); never mirrored
  // (the paper: all markers and items inside the camera's field of view; drawn again until so)
  const Vector2d corners[4] = {{0, 0}, {400, 0}, {400, 400}, {0, 400}};
  std::vector<cv::Point2f> from, to;
  auto inside = [&] {
    for (const auto& p : to)
      if (p.x < 8 || p.x > 632 || p.y < 8 || p.y > 472) return false;
    return !to.empty();
  };
  while (!inside()) {
  from.clear();
  to.clear();
  const double theta = 2 * M_PI * unit(rng), keystone = 0.55 + 0.45 * unit(rng), size = 300 + 80 * unit(rng);
  const cv::Point2f centre(static_cast<float>(320 + 30 * (unit(rng) - 0.5)), static_cast<float>(240 + 20 * (unit(rng) - 0.5)));
  for (const auto& c : corners) {
    from.push_back(canvas(c));
    Vector2d q = (c - Vector2d(200, 200)) / 400.0 * size;
    q.x() *= 1.0 - (1.0 - keystone) * (0.5 - c.y() / 400.0);  // y = 0 is the far edge
    q.y() *= 0.8;
    const Vector2d r(std::cos(theta) * q.x() - std::sin(theta) * q.y(), std::sin(theta) * q.x() + std::cos(theta) * q.y());
    to.emplace_back(centre.x + static_cast<float>(r.x()), centre.y + static_cast<float>(r.y()));
  }
  }
  const cv::Mat H = cv::getPerspectiveTransform(from, to);
  cv::Mat img;
  cv::warpPerspective(top, img, H, cv::Size(640, 480), cv::INTER_AREA, cv::BORDER_CONSTANT, cv::Scalar(70, 95, 120));

  // the webcam: light falling off across the picture, white balance and exposure off, noise,
  // blur, JPEG
  std::uniform_real_distribution<double> cast(0.8, 1.2), gain(0.6, 1.4), grad(-0.3, 0.3), noise(1, 4), blur(0.3, 1.0);
  const double gb = cast(rng), gg = cast(rng), gr = cast(rng), g = gain(rng), gx = grad(rng), gy = grad(rng);
  cv::Mat f;
  img.convertTo(f, CV_32FC3);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) {
      const double light = g * (1 + gx * (x / 640.0 - 0.5) + gy * (y / 480.0 - 0.5));
      auto& p = f.at<cv::Vec3f>(y, x);
      p[0] = static_cast<float>(p[0] * gb * light);
      p[1] = static_cast<float>(p[1] * gg * light);
      p[2] = static_cast<float>(p[2] * gr * light);
    }
  cv::Mat n(f.size(), CV_32FC3);
  cv::randn(n, 0, noise(rng));
  f += n;
  cv::GaussianBlur(f, f, cv::Size(0, 0), blur(rng));
  f.convertTo(img, CV_8UC3);  // saturates
  std::vector<uchar> jpg;
  cv::imencode(".jpg", img, jpg, {cv::IMWRITE_JPEG_QUALITY, static_cast<int>(60 + 35 * unit(rng))});
  s.bgr = cv::imdecode(jpg, cv::IMREAD_COLOR);
  return s;
}

}  // namespace

TEST(LocatorOtherRenderer, ScenesDrawnAnotherWayWithCastsAndExposureChangesAreLocated) {
  const char* seed = std::getenv("SABCI_SCENE_SEED");  // more scenes: other seeds (HACKING.md)
  std::mt19937 rng(seed ? static_cast<unsigned>(std::atoi(seed)) : 7u);
  VisionSettings settings;
  settings.correct_disk_height = false;  // the disk is drawn flat: this renderer has no camera pose
  int failures = 0;
  double worst = 0;
  for (int i = 0; i < 40; ++i) {
    const Scene s = drawScene(rng);
    const LocateResult r = Locator(settings).locate(s.bgr);
    const bool wrong = r.ok && r.disk.found && r.red.found && r.green.found &&
                       ((r.disk.table_mm - s.disk).norm() > 4.0 || (r.red.table_mm - s.red).norm() > 6.0 ||
                        (r.green.table_mm - s.green).norm() > 6.0);
    if (!r.ok || !r.disk.found || !r.red.found || !r.green.found || wrong) {
      ++failures;
      if (std::getenv("SABCI_KEEP_SCENES")) cv::imwrite("/tmp/other_scene_" + std::to_string(i) + ".png", s.bgr);
      ADD_FAILURE() << "scene " << i << ": " << r.error << r.disk.problem << r.red.problem << r.green.problem
                    << (wrong ? "an item found in the wrong place" : "");
      continue;
    }
    worst = std::max(worst, (r.disk.table_mm - s.disk).norm());
  }
  EXPECT_EQ(failures, 0);
  std::printf("40 scenes from another renderer: %d not located or misplaced; disk error at most %.2f mm\n", failures, worst);
}
