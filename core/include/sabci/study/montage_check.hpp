#pragma once
// The montage's go/no-go before a session as a Job (study/job.hpp; eeg::checkChannels for what it
// judges): `sabci-cli eeg check --rig R.yaml` and the console's File > Check the montage are
// fronts over it.
//
// open() loads the rig and opens its EEG source only (no servo bus, no camera); start() reads
// `seconds` of EEG on the calling thread (a live source in real time; a simulation as fast as the
// clock it is given lets it, the job's own SystemClock otherwise) and judges the last of them.
// abort() ends it early and judges what was read (kAborted with less than a second). It moves
// nothing: its emergency stop is an abort.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/eeg/signal_quality.hpp"
#include "sabci/rig/rig.hpp"
#include "sabci/station/station.hpp"
#include "sabci/study/job.hpp"
#include "sabci/time/clock.hpp"

namespace sabci::study {

struct MontageCheckConfig {
  rig::Rig rig;             // its EEG source and montage
  double seconds = 10;      // of EEG read and judged
  double mains_hz = 60;     // the lab's mains (the paper's: 60)
  std::string sim_profile;  // a simulated source's participant (empty: the rig's)
  std::uint64_t seed = 1;
  time::Clock* clock = nullptr;  // one the caller owns (tests: a VirtualClock); else a SystemClock
};

struct MontageCheckOutcome {
  std::vector<std::string> labels;
  double seconds = 0;    // judged
  std::string source;    // what was read ("sim: default", "file: ...", "lsl: ...")
  eeg::QualityCheck check;
};

class MontageCheck final : public Job {
 public:
  static Result<std::unique_ptr<MontageCheck>> open(const MontageCheckConfig& config);
  ~MontageCheck() override;
  // Reads and judges on the calling thread. Once.
  Result<MontageCheckOutcome> start();

  JobKind kind() const override { return JobKind::kMontageCheck; }
  bool movesArm() const override { return false; }
  void abort() override { aborted_ = true; }
  void emergencyStop() override { abort(); }
  void releaseStop() override {}
  bool stopEngaged() const override { return false; }
  JobProgress jobProgress() const override;

 private:
  explicit MontageCheck(MontageCheckConfig c) : config_(std::move(c)) {}
  MontageCheckConfig config_;
  std::unique_ptr<time::Clock> own_clock_;
  time::Clock* clock_ = nullptr;
  std::unique_ptr<station::Station> station_;
  std::atomic<bool> aborted_{false}, started_{false};
  mutable std::mutex mutex_;
  JobProgress progress_;
};

}  // namespace sabci::study
