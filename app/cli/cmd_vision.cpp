// sabci-cli locate / render-scene (CLI.md, "Vision").
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <opencv2/core/utils/logger.hpp>

#include "cli.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/vision/rig_vision.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;
using namespace sabci::vision;

rig::Rig rigOf(const Args& a) { return rig::loadRig(a.get("rig") ? std::filesystem::path(*a.get("rig")) : paths::defaultRig()); }

json xy(const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); }

int runLocate(const Args& a) {
  const std::string file = a.positional()[0];
  // OpenCV's own warning about a file it cannot decode stays out of the message (ours names it)
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  const cv::Mat img = cv::imread(file, cv::IMREAD_COLOR);
  if (img.empty()) {
    return fail(a, kUsage, file + ": not a readable image");
  }
  const Locator locator(settingsFromRig(rigOf(a)));
  const LocateResult r = locator.locate(img, a.has("top-view"));
  json j{{"ok", r.ok}, {"file", file}};
  if (!r.ok) j["error"] = r.error;
  json markers = json::object();
  for (const auto& [colour, m] : r.markers) markers[colourName(colour)] = xy(m.centroid_px);
  j["markers_px"] = markers;
  if (r.ok) {
    json h = json::array();
    for (int i = 0; i < 3; ++i) h.push_back(json::array({r.homography(i, 0), r.homography(i, 1), r.homography(i, 2)}));
    j["homography"] = h;
    j["reprojection_error_px"] = r.reprojection_error_px;
    json items = json::object(), missing = json::object();
    for (const auto& [name, d] : {std::pair{"disk", &r.disk}, std::pair{"red", &r.red}, std::pair{"green", &r.green}}) {
      if (d->found) items[name] = xy(d->robot_mm);
      else missing[name] = d->problem;
    }
    j["items_mm"] = items;
    if (!missing.empty()) j["items_missing"] = missing;
    if (!r.left_target.empty()) {
      j["left_target"] = r.left_target;
      j["right_target"] = r.right_target;
    }
    if (const auto out = a.get("top-view"); out && !cv::imwrite(*out, r.top_view)) {
      return fail(a, kRuntime, "cannot write " + *out);
    }
  }
  if (a.json()) {
    std::cout << j.dump(2) << "\n";
  } else if (r.ok) {
    std::printf("homography from 16 marker corners, reprojection error %.2f px\n", r.reprojection_error_px);
    for (const auto& [name, d] : {std::pair{"disk", &r.disk}, std::pair{"red", &r.red}, std::pair{"green", &r.green}})
      if (d->found) std::printf("%-5s x %7.1f  y %7.1f mm (robot frame)\n", name, d->robot_mm.x(), d->robot_mm.y());
      else std::printf("%-5s not found\n", name);
    if (!r.left_target.empty()) std::printf("left target: %s, right target: %s\n", r.left_target.c_str(), r.right_target.c_str());
  }
  if (!r.ok) {
    return fail(a, kVisionFailed, r.error);
  }
  return kOk;
}

Eigen::Vector2d point(const Args& a, const char* name, Eigen::Vector2d fallback) {
  if (!a.has(name)) return fallback;
  const auto v = parseList(*a.get(name), std::string("--") + name, 2);
  return {v[0], v[1]};
}

int runRender(const Args& a) {
  const auto out = a.get("out");
  if (!out) throw UsageError("--out F.png is required");
  TableItems items;
  items.disk = point(a, "disk", items.disk);
  items.red = point(a, "red", items.red);
  items.green = point(a, "green", items.green);
  const std::string preset = a.get("camera", "paper");
  auto cam = CameraModel::preset(preset);
  if (!cam) throw UsageError("--camera: unknown preset '" + preset + "' (overhead, paper, tilt45, side)");
  Photometry ph;
  ph.light_gain = a.number("light", 1.0);
  ph.seed = static_cast<std::uint64_t>(a.number("seed", 1));
  const cv::Mat img = renderScene(*cam, items, ph);
  if (!cv::imwrite(*out, img)) {
    return fail(a, kRuntime, "cannot write " + *out);
  }
  return kOk;
}

}  // namespace

Command visionLocate() {
  Command c;
  c.name = "locate";
  c.summary = "find the markers, the disk and the targets in a camera image (robot frame, mm)";
  c.usage = "IMAGE [--rig F] [--json] [--top-view OUT.png]";
  c.options = {{"rig", "R.yaml", "rig: camera calibration and colour thresholds (default: resources/rigs/sim.yaml)", Check::kInput},
               {"top-view", "OUT.png", "write the 400 x 400 px top view (1 px = 1 mm)"},
               {"json", "", "JSON output"}};
  c.minPositional = c.maxPositional = 1;
  c.positionalInputs = true;
  c.run = runLocate;
  return c;
}

Command visionRenderScene() {
  Command c;
  c.name = "render-scene";
  c.summary = "render the simulated camera's view of the table (positions in the table frame, mm)";
  c.usage = "[--disk U,V] [--red U,V] [--green U,V] [--camera PRESET] --out F.png";
  c.options = {{"disk", "U,V", "disk centre (default 200,200)"},
               {"red", "U,V", "red target centre (default 100,120)"},
               {"green", "U,V", "green target centre (default 300,120)"},
               {"camera", "PRESET", "overhead | paper | tilt45 | side (default paper)"},
               {"light", "GAIN", "lighting gain, 1 = nominal", Check::kNumber},
               {"seed", "N", "sensor noise seed", Check::kCount},
               {"out", "F.png", "output image"}};
  c.run = runRender;
  return c;
}

}  // namespace sabci::cli
