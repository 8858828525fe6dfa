// sabci-cli render-scene + locate, and a covered marker -> exit 4 naming it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli/cli_test_util.hpp"

using nlohmann::json;

TEST(CliVision, RenderThenLocateInTheRobotFrame) {
  const std::string img = "/tmp/sabci_cli_scene_" + std::to_string(::getpid()) + ".png";
  ASSERT_EQ(runCli("render-scene --disk 150,250 --red 80,100 --green 320,150 --camera tilt45 --out " + img).status, 0);
  const CliRun r = runCli("locate --json " + img);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["ok"].get<bool>());
  for (const char* m : {"cyan", "orange", "magenta", "yellow"}) EXPECT_EQ(j["markers_px"][m].size(), 2u) << m;
  EXPECT_EQ(j["homography"].size(), 3u);
  EXPECT_LT(j["reprojection_error_px"].get<double>(), 1.0);
  // robot frame: x = u - 200, y = 400 - v
  EXPECT_NEAR(j["items_mm"]["disk"][0].get<double>(), -50.0, 1.5);
  EXPECT_NEAR(j["items_mm"]["disk"][1].get<double>(), 150.0, 1.5);
  EXPECT_NEAR(j["items_mm"]["red"][0].get<double>(), -120.0, 1.5);
  EXPECT_NEAR(j["items_mm"]["red"][1].get<double>(), 300.0, 1.5);
  EXPECT_NEAR(j["items_mm"]["green"][0].get<double>(), 120.0, 1.5);
  EXPECT_NEAR(j["items_mm"]["green"][1].get<double>(), 250.0, 1.5);
  EXPECT_EQ(j["left_target"], "red");
  std::remove(img.c_str());
}

TEST(CliVision, ACoveredMarkerExits4NamingIt) {
  const std::string img = "/tmp/sabci_cli_covered_" + std::to_string(::getpid()) + ".png";
  ASSERT_EQ(runCli("render-scene --camera overhead --out " + img).status, 0);
  const json before = json::parse(runCli("locate --json " + img).out);
  const double mx = before["markers_px"]["magenta"][0].get<double>(), my = before["markers_px"]["magenta"][1].get<double>();
  cv::Mat m = cv::imread(img);
  cv::circle(m, cv::Point(static_cast<int>(mx), static_cast<int>(my)), 45, cv::Scalar(200, 200, 200), -1);  // a hand over it
  cv::imwrite(img, m);
  const CliRun r = runCli("locate --json " + img);
  EXPECT_EQ(r.status, 4);
  const json j = json::parse(r.out);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_EQ(j["error"], "marker magenta not found");
  EXPECT_NE(r.err.find("marker magenta not found"), std::string::npos);
  std::remove(img.c_str());
  EXPECT_EQ(runCli("locate /nonexistent.png").status, 2);
}
