#include "sabci/vision/rig_vision.hpp"

namespace sabci::vision {

VisionSettings settingsFromRig(const rig::Rig& rig) {
  VisionSettings s;
  if (!rig.camera_calibration.empty()) s.calibration = loadCalibration(rig.camera_calibration);
  const std::pair<const char*, Colour> names[] = {{"cyan", Colour::kCyan}, {"orange", Colour::kOrange},
                                                  {"magenta", Colour::kMagenta}, {"yellow", Colour::kYellow},
                                                  {"disk", Colour::kBlue}, {"red", Colour::kRed},
                                                  {"green", Colour::kGreen}};
  for (const auto& [name, colour] : names)
    if (const auto it = rig.colour_thresholds.find(name); it != rig.colour_thresholds.end())
      s.thresholds.ranges[colour] = {it->second.h_lo, it->second.h_hi, it->second.s_min, it->second.v_min};
  return s;
}

Result<std::unique_ptr<Camera>> openCamera(const rig::Rig& rig, std::function<TableItems()> world) {
  if (rig.camera.isSimulated()) {
    auto model = CameraModel::preset(rig.sim_camera);
    if (!model) return makeError(ErrorCode::kBadInput, "unknown simulated camera preset " + rig.sim_camera);
    if (!rig.camera_calibration.empty()) model->intrinsics = loadCalibration(rig.camera_calibration);
    return std::unique_ptr<Camera>(std::make_unique<SimulatedCamera>(*model, std::move(world)));
  }
  auto cam = OpenCvCamera::open(rig.camera.arg);
  if (!cam) return cam.error();
  return std::unique_ptr<Camera>(std::move(cam.value()));
}

}  // namespace sabci::vision
