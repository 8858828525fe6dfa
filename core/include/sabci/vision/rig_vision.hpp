#pragma once
// Vision settings and the camera a rig names.
#include <memory>

#include "sabci/rig/rig.hpp"
#include "sabci/vision/camera.hpp"
#include "sabci/vision/locator.hpp"

namespace sabci::vision {

VisionSettings settingsFromRig(const rig::Rig& rig);  // throws LoadError for a bad calibration
// camera: sim -> SimulatedCamera over `world`; v4l2:N / file:PATH -> OpenCvCamera.
Result<std::unique_ptr<Camera>> openCamera(const rig::Rig& rig, std::function<TableItems()> world);

}  // namespace sabci::vision
