#pragma once
// A protocol file (protocols/*.yaml): the timeline of one run of the paper's training, cued or
// uncued stimuli (sections 3.1-3.5), validated on loading.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sabci/common/vocabulary.hpp"

namespace sabci::protocol {

using sabci::Bci;  // common/vocabulary: one definition of the BCI kinds and their names
enum class Order { kSeededRandom, kFixed };

// What the participant's screen shows besides the stimulus (paper, Figures 10-11): process
// control had three windows (stimulus, the axis the robot moves along, the robot and its
// movements), goal selection two (stimulus, the transformed camera image). YAML names:
// stimulus, axis, robot, camera.
enum class ParticipantPane { kStimulus, kAxis, kRobot, kCamera };
std::string_view paneName(ParticipantPane p);
// The paper's layout for a BCI kind: process control {stimulus, axis, robot}, goal selection
// {stimulus, camera}, training (any) {stimulus}.
std::vector<ParticipantPane> defaultParticipantView(Bci bci);

struct Protocol {
  std::filesystem::path file;
  std::string name;
  Bci bci = Bci::kAny;
  double baseline_s = 15;
  int runs_per_session = 1;
  std::vector<std::pair<Cue, int>> classes;  // LHIM, RHIM, REST or IMAGINE, with counts
  Order order = Order::kSeededRandom;
  double cross_s = 2, beep_s = 0, stimulus_s = 4;
  double inter_stimulus_min_s = 2, inter_stimulus_max_s = 4;
  bool classify = false;
  bool ask_intent = false;
  std::optional<Eigen::Vector3d> home_mm, target_mm;
  // `participant_view`: the panes of the participant's screen, the stimulus first; the
  // paper's layout for the BCI kind when the file does not say.
  std::vector<ParticipantPane> participant_view;
  // `participant_coordinates`: the participant's robot and camera panes print positions in mm
  // (the effector's, the items'); off by default: the paper's participants saw the scene, not numbers.
  bool participant_coordinates = false;

  int stimulusCount() const;
  bool cued() const;  // stimuli name the class (arrows / black screen), not "Imagine"
};

// Throws LoadError "file:line: field: problem"; nothing half-loaded escapes.
Protocol loadProtocol(const std::filesystem::path& file);
// Bounds on what a protocol file may ask for (a study's sessions are far inside them).
constexpr double kMaxDuration_s = 3600;  // any one phase, and the inter-stimulus interval
constexpr int kMaxStimuli = 1000, kMaxRuns = 100;

Protocol parseProtocol(const std::string& yaml_text, const std::string& name);

// The stimuli of one run in presentation order: seeded random (same seed, same order) or as listed.
std::vector<Cue> stimulusOrder(const Protocol& p, std::uint64_t seed);

}  // namespace sabci::protocol
