// Vision against rendered scenes with known truth: random items, tilts up to 45°, lighting
// ±40 %, white balance, noise, blur, JPEG.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "sabci/vision/locator.hpp"
#include "sabci/vision/scene_renderer.hpp"

using namespace sabci::vision;
using Eigen::Vector2d;

namespace {
// Items inside the square, not on the markers, targets apart, the disk anywhere free.
TableItems randomItems(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(60, 340);
  TableItems it;
  do {
    it.red = {u(rng), u(rng)};
    it.green = {u(rng), u(rng)};
  } while ((it.red - it.green).norm() < 2 * kTargetRadiusMm + 10);
  do {
    it.disk = {u(rng), u(rng)};
  } while ((it.disk - it.red).norm() < kTargetRadiusMm + kDiskRadiusMm + 3 ||
           (it.disk - it.green).norm() < kTargetRadiusMm + kDiskRadiusMm + 3);
  return it;
}
double percentile95(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(0.95 * (v.size() - 1))];
}
}  // namespace

TEST(Locator, ItemCentresWithin1point5mmAtThe95thPercentile) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> tilt(0, 45), az(0, 360), dist(700, 900), roll(-8, 8), gain(0.6, 1.4),
      grad(-0.3, 0.3), wb(0.9, 1.1), noise(1, 5), blur(0.3, 1.2);
  std::uniform_int_distribution<int> jpeg(60, 95);
  std::vector<double> disk_err, target_err;
  int scenes = 0, failures = 0;
  for (int i = 0; i < 40; ++i) {
    // drawn one by one: the order of a call's arguments is unspecified (GCC and clang differ,
    // which gave the two compilers different scenes); this is the order GCC used
    const double roll_deg = roll(rng), dist_mm = dist(rng), az_deg = az(rng), tilt_deg = tilt(rng);
    const CameraModel cam = CameraModel::orbit(Intrinsics{}, tilt_deg, az_deg, dist_mm, roll_deg);
    const TableItems items = randomItems(rng);
    Photometry ph;
    ph.light_gain = gain(rng);
    ph.gradient = {grad(rng), grad(rng)};
    ph.white_balance = {wb(rng), 1.0, wb(rng)};
    ph.noise_sigma = noise(rng);
    ph.blur_sigma_px = blur(rng);
    ph.jpeg_quality = jpeg(rng);
    ph.seed = static_cast<std::uint64_t>(i);
    const cv::Mat img = renderScene(cam, items, ph);
    VisionSettings s;
    s.calibration = cam.intrinsics;
    const LocateResult r = Locator(s).locate(img);
    ++scenes;
    if (!r.ok || !r.disk.found || !r.red.found || !r.green.found) {
      ++failures;
      ADD_FAILURE() << "scene " << i << " (light " << ph.light_gain << ", wb R " << ph.white_balance[0] << " B "
                    << ph.white_balance[2] << "; gains B " << r.white_balance[0] << " G " << r.white_balance[1] << " R "
                    << r.white_balance[2] << "): " << r.error << r.disk.problem << r.red.problem << r.green.problem;
      continue;
    }
    disk_err.push_back((r.disk.table_mm - items.disk).norm());
    target_err.push_back((r.red.table_mm - items.red).norm());
    target_err.push_back((r.green.table_mm - items.green).norm());
    EXPECT_LT(r.reprojection_error_px, 2.0);
    // left/right by robot x
    EXPECT_EQ(r.left_target, tableToRobot(items.red).x() < tableToRobot(items.green).x() ? "red" : "green");
  }
  ASSERT_FALSE(disk_err.empty());
  const double disk95 = percentile95(disk_err), target95 = percentile95(target_err);
  EXPECT_LT(disk95, 1.5);
  EXPECT_LT(target95, 1.5);
  std::printf("%d scenes, %d failed; 95th percentile error: disk %.2f mm, targets %.2f mm (max %.2f / %.2f)\n", scenes,
              failures, disk95, target95, *std::max_element(disk_err.begin(), disk_err.end()),
              *std::max_element(target_err.begin(), target_err.end()));
}

// Issue 19, item 5: real webcams drift in white balance and exposure. Casts up to ±20 % per
// channel (each of B, G, R drawn in [0.8, 1.2]) and an auto-exposure change between frames
// (gain 0.6-1.4), with tilt, lighting gradient, noise, blur and JPEG: every scene is located.
TEST(Locator, ColourCastsUpTo20PercentAndExposureChangesAreAllLocated) {
  const char* seed = std::getenv("SABCI_SCENE_SEED");  // more scenes: other seeds (HACKING.md)
  std::mt19937 rng(seed ? static_cast<unsigned>(std::atoi(seed)) : 23u);
  std::uniform_real_distribution<double> tilt(0, 45), az(0, 360), dist(700, 900), gain(0.6, 1.4), grad(-0.3, 0.3),
      cast(0.8, 1.2), noise(1, 4), blur(0.3, 1.0);
  std::uniform_int_distribution<int> jpeg(60, 95);
  int failures = 0;
  std::vector<double> err;
  for (int i = 0; i < 40; ++i) {
    const double tilt_deg = tilt(rng), az_deg = az(rng), dist_mm = dist(rng);
    const CameraModel cam = CameraModel::orbit(Intrinsics{}, tilt_deg, az_deg, dist_mm, 0.0);
    const TableItems items = randomItems(rng);
    Photometry ph;
    ph.light_gain = gain(rng);
    ph.gradient = {grad(rng), grad(rng)};
    const double b = cast(rng), g = cast(rng), r = cast(rng);
    ph.white_balance = {r, g, b};  // R, G, B gains
    ph.noise_sigma = noise(rng);
    ph.blur_sigma_px = blur(rng);
    ph.jpeg_quality = jpeg(rng);
    ph.seed = static_cast<std::uint64_t>(100 + i);
    VisionSettings s;
    s.calibration = cam.intrinsics;
    const cv::Mat scene = renderScene(cam, items, ph);
    const LocateResult res = Locator(s).locate(scene);
    if (!res.ok || !res.disk.found || !res.red.found || !res.green.found) {
      ++failures;
      if (std::getenv("SABCI_KEEP_SCENES")) cv::imwrite("/tmp/cast_scene_" + std::to_string(i) + ".png", scene);
      ADD_FAILURE() << "scene " << i << " (cast B " << b << " G " << g << " R " << r << ", gain " << ph.light_gain
                    << "; gains B " << res.white_balance[0] << " G " << res.white_balance[1] << " R " << res.white_balance[2]
                    << "): " << res.error << res.disk.problem << res.red.problem << res.green.problem;
      continue;
    }
    err.push_back((res.disk.table_mm - items.disk).norm());
  }
  EXPECT_EQ(failures, 0);
  if (!err.empty()) std::printf("40 scenes with casts up to 20 %%: %d failed; disk 95th percentile %.2f mm\n", failures, percentile95(err));
}

TEST(Locator, DiskHeightCorrectionMatters) {
  // At 45° the disk's top and side displace its blob by millimetres; the model removes it.
  const CameraModel cam = *CameraModel::preset("tilt45");
  TableItems items;
  items.disk = {200, 260};
  const cv::Mat img = renderScene(cam, items);
  VisionSettings with;
  with.calibration = cam.intrinsics;
  VisionSettings without = with;
  without.correct_disk_height = false;
  const double e_with = (Locator(with).locate(img).disk.table_mm - items.disk).norm();
  const double e_without = (Locator(without).locate(img).disk.table_mm - items.disk).norm();
  EXPECT_LT(e_with, 0.8);
  EXPECT_GT(e_without, 2.0);
}

TEST(Locator, ACoveredMarkerIsNamed) {
  const CameraModel cam = *CameraModel::preset("paper");
  TableItems items;
  cv::Mat img = renderScene(cam, items);
  // cover the orange marker with a grey card
  const auto c = cam.project(Eigen::Vector3d(385, 15, 0));
  cv::circle(img, cv::Point(static_cast<int>(c->x()), static_cast<int>(c->y())), 30, cv::Scalar(120, 120, 120), -1);
  VisionSettings s;
  s.calibration = cam.intrinsics;
  const LocateResult r = Locator(s).locate(img);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "marker orange not found");
  // live: the last good homography is kept and flagged stale, items still located
  TrackedLocator live(s);
  const LocateResult first = live.update(renderScene(cam, items));
  ASSERT_TRUE(first.ok);
  EXPECT_FALSE(first.stale);
  const LocateResult second = live.update(img);
  EXPECT_TRUE(second.ok);
  EXPECT_TRUE(second.stale);
  EXPECT_EQ(second.error, "marker orange not found");
  EXPECT_TRUE(second.disk.found);
  EXPECT_LT((second.disk.table_mm - items.disk).norm(), 1.5);
}

TEST(Locator, MissingItemsAndAmbiguousMarkersAreStates) {
  const CameraModel cam = *CameraModel::preset("overhead");
  TableItems items;
  items.green_present = false;
  VisionSettings s;
  s.calibration = cam.intrinsics;
  cv::Mat img = renderScene(cam, items);
  LocateResult r = Locator(s).locate(img);
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.green.found);
  EXPECT_EQ(r.green.problem, "green not found");
  EXPECT_TRUE(r.left_target.empty());
  // a second cyan square of the same size on the table: which one is the marker?
  const auto p = cam.project(Eigen::Vector3d(200, 60, 0));
  const auto q = cam.project(Eigen::Vector3d(230, 90, 0));
  cv::rectangle(img, cv::Point(int(p->x()), int(p->y())), cv::Point(int(q->x()), int(q->y())), cv::Scalar(239, 174, 0), -1);
  r = Locator(s).locate(img);
  // the known layout tells: only the corner square fits one homography with the other three
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.markers_by_layout);
  const auto cyan = cam.project(Eigen::Vector3d(15, 15, 0));
  EXPECT_LT((r.markers[Colour::kCyan].centroid_px - *cyan).norm(), 8.0);  // undistorted; the other square is 200 mm away
  EXPECT_LT(r.reprojection_error_px, 1.0);
  // with a marker covered as well, nothing tells: a state, named
  const auto m = cam.project(Eigen::Vector3d(15, 385, 0));
  cv::circle(img, cv::Point(int(m->x()), int(m->y())), 30, cv::Scalar(120, 120, 120), -1);
  r = Locator(s).locate(img);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "marker cyan ambiguous (2 candidates); marker magenta not found");
}

TEST(Locator, ThresholdsFromClickedPixels) {
  // a few samples of the red sticker under two lightings, across the hue wrap
  const std::vector<cv::Vec3b> red{{40, 30, 220}, {30, 20, 180}, {45, 28, 240}, {60, 40, 200}, {35, 20, 150}};
  const HsvRange r = rangeFromSamples(red);
  EXPECT_TRUE(r.wraps());
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(38, 25, 210)), hsv;
  cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
  EXPECT_TRUE(r.contains(hsv.at<cv::Vec3b>(0, 0)));
  cv::Mat orange(1, 1, CV_8UC3, cv::Scalar(0, 127, 255));
  cv::cvtColor(orange, hsv, cv::COLOR_BGR2HSV);
  EXPECT_FALSE(r.contains(hsv.at<cv::Vec3b>(0, 0)));
  cv::Mat white(1, 1, CV_8UC3, cv::Scalar(230, 230, 236));
  cv::cvtColor(white, hsv, cv::COLOR_BGR2HSV);
  EXPECT_FALSE(r.contains(hsv.at<cv::Vec3b>(0, 0)));
}

TEST(CameraModel, ProjectionAndRaysAgree) {
  const CameraModel cam = *CameraModel::preset("tilt45");
  for (const Eigen::Vector3d w : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(400, 400, 0), Eigen::Vector3d(123, 321, 6)}) {
    const auto px = cam.project(w);
    ASSERT_TRUE(px.has_value());
    const Eigen::Vector3d d = cam.rayDirection(*px);
    const Eigen::Vector3d toward = (w - cam.centre()).normalized();
    EXPECT_LT((d - toward).norm(), 1e-6);
  }
  // the homography's camera pose recovers the camera centre
  std::vector<cv::Point2d> img, tab;
  for (Colour m : kMarkers)
    for (const auto& c : markerCorners(m)) {
      const auto p = cam.project(Eigen::Vector3d(c.x(), c.y(), 0));
      const Eigen::Vector2d n = cam.undistortNormalised(*p);
      img.emplace_back(cam.intrinsics.fx * n.x() + cam.intrinsics.cx, cam.intrinsics.fy * n.y() + cam.intrinsics.cy);
      tab.emplace_back(c.x(), c.y());
    }
  cv::Mat H = cv::findHomography(tab, img, 0);
  Eigen::Matrix3d He;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) He(r, c) = H.at<double>(r, c);
  const CameraPose pose = poseFromHomography(He, cam.intrinsics.K());
  EXPECT_LT((pose.centre() - cam.centre()).norm(), 0.5);
}
