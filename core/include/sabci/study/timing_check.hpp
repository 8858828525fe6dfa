#pragma once
// The timing self-test before a study (docs/timing.md; `sabci-cli timing check`, the console's
// Timing check): a short run of the `timing-check` protocol (N flashes of the photodiode patch,
// each after a beep) on the rig, recorded under ROOT/derivatives/sabci-timing/checks (a BIDS tree
// of its own: participant "check", task timingcheck), measured by analysis::measureRecording and
// judged against the rig's limits (sensors.check): the stimulus lag's SD at most one frame, the
// beep's at most 2 ms, no onset missed or extra. The verdict is written beside the recording
// (checks/<date>_<rig>_run-N.json), where a rig that requires a check today finds it.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sabci/analysis/timing.hpp"
#include "sabci/study/run.hpp"

namespace sabci::study {

struct TimingCheckConfig {
  std::filesystem::path rig_file, root;  // root: the study's data folder (the runs' --out)
  int flashes = 0;                       // 0: the rig's sensors.check.flashes
  Speed speed = Speed::kMax;             // kMax on a simulated rig only (as Run)
  bool expect_displayed = false;         // a participant window reports the frames (the console)
  std::uint64_t seed = 1;
  MonitorSettings monitor;
};

struct TimingCheckOutcome {
  bool passed = false;
  std::vector<std::string> failures;  // what was over the limits, as people say it
  double display_limit_ms = 0, audio_limit_ms = 0;
  analysis::RecordingTiming timing;
  std::filesystem::path recording, verdict_file;
  std::string rig, date;  // the rig's name, the local date (YYYY-MM-DD)
};
nlohmann::json timingCheckJson(const TimingCheckOutcome& o);

// Where a root's checks are, and whether one of them passed today for the rig named `rig`.
std::filesystem::path timingChecksDir(const std::filesystem::path& root);
bool passedTimingCheckToday(const std::filesystem::path& root, const std::string& rig);
std::string localDate();  // YYYY-MM-DD

class TimingCheck final : public Job {
 public:
  // Refuses a rig without a photodiode or an audio channel, and a real amplifier with no window to
  // flash (expect_displayed false and the EEG not simulated: "from the console").
  static Result<std::unique_ptr<TimingCheck>> open(const TimingCheckConfig& c);
  Result<TimingCheckOutcome> start();
  Run& run() { return *run_; }  // its observers, its progress

  JobKind kind() const override { return JobKind::kTimingCheck; }
  bool movesArm() const override { return false; }
  void abort() override { run_->abort(); }
  void emergencyStop() override { run_->emergencyStop(); }
  void releaseStop() override { run_->releaseStop(); }
  bool stopEngaged() const override { return run_->stopEngaged(); }
  JobProgress jobProgress() const override { return run_->jobProgress(); }

 private:
  TimingCheck() = default;
  TimingCheckConfig config_;
  rig::Rig rig_;
  std::unique_ptr<Run> run_;
};

}  // namespace sabci::study
