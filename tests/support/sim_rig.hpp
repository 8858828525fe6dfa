#pragma once
// What many tests start from: the shipped simulated rig, its arm model and servo ids, a rig
// file like it with another EEG source, and a scratch folder of their own.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sabci/common/paths.hpp"
#include "sabci/kinematics/arm_model.hpp"
#include "sabci/rig/rig.hpp"

namespace sabci::test {

inline const kinematics::ArmModel& armModel() {
  static const auto m = kinematics::ArmModel::fromUrdfFile(paths::resourcesDir() / "robot" / "ax18a_arm.urdf");
  return m;
}

inline const rig::Rig& simRig() {
  static const rig::Rig r = rig::loadRig(paths::defaultRig());
  return r;
}

inline std::vector<std::uint8_t> simServoIds() {
  std::vector<std::uint8_t> ids;
  for (const auto& s : simRig().servos) ids.push_back(static_cast<std::uint8_t>(s.id));
  return ids;
}

// An empty folder under the system's temporary one, unique to this process.
inline std::filesystem::path scratch(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("sabci_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The simulated rig with another EEG source, written to `file` (its relative paths fall back to
// resources/).
inline std::filesystem::path simRigWithEeg(const std::filesystem::path& file, const std::string& eeg) {
  std::ifstream in(paths::defaultRig());
  std::stringstream text;
  text << in.rdbuf();
  std::string rig = text.str();
  const auto at = rig.find("eeg: sim");
  EXPECT_NE(at, std::string::npos) << "the shipped rig has no 'eeg: sim'";
  if (at != std::string::npos) rig.replace(at, 8, "eeg: " + eeg);
  std::ofstream(file) << rig;
  return file;
}

}  // namespace sabci::test
