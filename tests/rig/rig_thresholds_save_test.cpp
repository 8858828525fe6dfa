// The colour-calibration dialog's save: thresholds written into a rig file keep every other
// line and comment, load back exactly, and a failed save changes nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sabci/common/load_error.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/rig/rig.hpp"

namespace sabci::rig {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path freshCopy(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sabci_rig_save_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::copy_file(paths::defaultRig(), p, fs::copy_options::overwrite_existing);
  return p;
}

TEST(RigThresholdsSave, ReplacesOnlyTheThresholdsAndLoadsBack) {
  const fs::path p = freshCopy("a.yaml");
  const std::string before = slurp(p);
  saveColourThresholds(p, {{"red", {172, 7, 120, 60}}, {"cyan", {85, 100, 90, 80}}});
  const Rig r = loadRig(p);
  ASSERT_EQ(r.colour_thresholds.size(), 2u);
  EXPECT_EQ(r.colour_thresholds.at("red").h_lo, 172);
  EXPECT_EQ(r.colour_thresholds.at("red").h_hi, 7);
  EXPECT_EQ(r.colour_thresholds.at("cyan").s_min, 90);
  EXPECT_EQ(r.colour_thresholds.at("cyan").v_min, 80);
  const std::string after = slurp(p);
  EXPECT_NE(after.find("# The simulated rig"), std::string::npos);  // comments kept
  EXPECT_NE(after.find("  sim_camera: paper"), std::string::npos);
  EXPECT_EQ(slurp(p.string() + ".bak"), before);
  // saving again replaces the entry instead of adding a second one
  saveColourThresholds(p, {{"green", {50, 70, 100, 50}}});
  const Rig again = loadRig(p);
  ASSERT_EQ(again.colour_thresholds.size(), 1u);
  EXPECT_EQ(again.colour_thresholds.at("green").h_hi, 70);
  const std::string text = slurp(p);
  EXPECT_EQ(text.find("\n  thresholds:"), text.rfind("\n  thresholds:"));  // (the comment has one too)
  EXPECT_EQ(again.urdf, loadRig(paths::defaultRig()).urdf);
}

TEST(RigThresholdsSave, AddsAVisionBlockWhenThereIsNone) {
  const fs::path p = freshCopy("b.yaml");
  std::ofstream(p) << "name: bare\nurdf: robot/ax18a_arm.urdf\n";
  saveColourThresholds(p, {{"disk", {100, 130, 80, 40}}});
  EXPECT_EQ(loadRig(p).colour_thresholds.at("disk").h_lo, 100);
  EXPECT_EQ(loadRig(p).name, "bare");
}

TEST(RigThresholdsSave, ABadValueIsRefusedAndTheFileIsUnchanged) {
  const fs::path p = freshCopy("c.yaml");
  const std::string before = slurp(p);
  EXPECT_THROW(saveColourThresholds(p, {{"red", {172, 200, 120, 60}}}), LoadError);  // hue 200 > 179
  EXPECT_EQ(slurp(p), before);
}

}  // namespace
}  // namespace sabci::rig
