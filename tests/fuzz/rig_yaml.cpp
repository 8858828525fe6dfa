// A rig file (its devices, servos, montage, vision calibration).
#include <string>

#include "fuzz_target.hpp"
#include "sabci/common/load_error.hpp"
#include "sabci/rig/rig.hpp"
#include "sabci/vision/rig_vision.hpp"

SABCI_FUZZ_TARGET(rig_yaml) {
  try {
    const auto r = sabci::rig::parseRig(std::string(sabci::fuzz::text(data, size)), "fuzz.yaml", "/nonexistent");
    (void)sabci::vision::settingsFromRig(r);
  } catch (const sabci::LoadError&) {
  }
  return 0;
}
