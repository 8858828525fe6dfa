#pragma once
// A simulated dataset for evaluation at scale (issue 33; `sabci-cli simulate-dataset`): N
// participants, each a profile drawn with spread around a base one (motor-imagery skill from
// none to strong, individual mu/beta bands, rhythm and background levels, from session 2 on a
// cap placed elsewhere), S sessions each of R training runs of the `training` protocol, recorded
// by study::Run on the simulated rig as any study is (BIDS under ROOT). Each participant's profile
// is written to ROOT/sourcedata/sabci-profiles/sub-<ID>.yaml (a participant profile file: the
// spread is on record, and `run --sim-profile FILE` records more of the same participant).
// Deterministic: the same seed gives the same profiles and recordings.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/eeg/participant_profile.hpp"
#include "sabci/study/job.hpp"

namespace sabci::study {

struct SimulatedDatasetConfig {
  std::filesystem::path root;
  int participants = 10, sessions = 1;
  int runs = 2;  // training runs per session (30 stimuli each: 10 per class)
  std::uint64_t seed = 1;
  std::string base_profile = "default";  // resources/participants/NAME.yaml
};

struct SimulatedDatasetOutcome {
  int participants = 0, sessions = 0, runs = 0;  // recorded (all of them unless aborted)
  bool aborted = false;
  std::vector<std::string> subjects;                 // sub-<ID> labels, 001...
  std::vector<std::filesystem::path> profile_files;  // one per participant
  double wall_s = 0;
};

// Participant `index` (1-based) of a dataset drawn with `seed`: `base` with spread (see above).
eeg::ParticipantProfile spreadProfile(const eeg::ParticipantProfile& base, int index, std::uint64_t seed, int sessions);
// The profile as a participant profile file (resources/participants' format), loadable by
// eeg::loadProfile to the same values.
std::string profileYaml(const eeg::ParticipantProfile& p);
// 001, 002, ... (as many digits as the count needs, at least 3)
std::string subjectLabel(int index, int participants);

class SimulatedDataset final : public Job {
 public:
  // Refuses counts out of range (1..1000 participants, 1..20 sessions, 1..20 runs), an unknown
  // base profile and a root that already holds a dataset's subject of the same label.
  static Result<std::unique_ptr<SimulatedDataset>> open(const SimulatedDatasetConfig& c);
  Result<SimulatedDatasetOutcome> start();
  JobKind kind() const override { return JobKind::kSimulatedDataset; }
  bool movesArm() const override { return false; }
  void abort() override { aborted_ = true; }
  void emergencyStop() override { aborted_ = true; }
  void releaseStop() override {}
  bool stopEngaged() const override { return false; }
  JobProgress jobProgress() const override;

 private:
  SimulatedDataset() = default;
  SimulatedDatasetConfig config_;
  eeg::ParticipantProfile base_;
  std::atomic<bool> aborted_{false};
  mutable std::mutex mutex_;
  JobProgress progress_;
};

}  // namespace sabci::study
