#pragma once
// One run of a study, end to end (what `sabci-cli run` and the console's Start do): the rig's
// devices opened, the protocol's timeline on a clock (a VirtualClock at --speed max, the wall
// clock at --speed 1), the model's online decoder, the BCI's controller, the simulated
// participant's behaviour (on a simulated rig), and the recorder writing the BIDS-EEG files.
#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sabci/analysis/performance.hpp"
#include "sabci/protocol/session_engine.hpp"
#include "sabci/session/recorder.hpp"
#include "sabci/station/station.hpp"

namespace sabci::study {

enum class Speed { kMax, kRealTime };

struct RunConfig {
  std::filesystem::path protocol_file, rig_file, model_file, root;
  std::string participant = "01";
  int session = 1;
  int run = 0;  // 0: the next free run number of this task in the session
  Speed speed = Speed::kMax;
  // kRealTime only: the clock runs `rate` times faster than the wall clock (> 1 only on a fully
  // simulated rig: the console's watchable rehearsals).
  double rate = 1.0;
  std::uint64_t seed = 1;
  std::string sim_profile;  // empty: the rig's
  bool expect_displayed = false;
  bool lsl_markers = false;                           // publish sabci-markers and sabci-decisions
  bool lsl_eeg = false;                               // and the EEG the session reads, as sabci-eeg
  std::vector<protocol::SessionObserver*> observers;  // GUI, LSL markers, ...
  protocol::IntentSource* intents =
      nullptr;  // uncued goal-selection with a real participant (a simulated one answers itself)
  // Called once everything is open, before the baseline starts (the GUI keeps the engine and
  // station to pause, abort and e-stop).
  std::function<void(protocol::SessionEngine&, station::Station&)> on_ready;
  // Called when the run is over, while the engine and station still exist.
  std::function<void()> on_done;
};

struct RunOutcome {
  std::string protocol;
  std::string bci;  // process-control | goal-selection | any
  int run = 0;
  int trials = 0;
  bool aborted = false;
  analysis::RunPerformance performance;
  session::RecordedFiles files;
  double virtual_s = 0, wall_s = 0;
  std::vector<protocol::TrialDecision> decisions;
  std::vector<protocol::ActionReport> actions;
};

// Throws LoadError (file:line: field) for bad protocol, rig or model files before anything
// starts; device and run failures are errors.
Result<RunOutcome> runProtocol(const RunConfig& config);

const char* bciName(protocol::Bci b);

}  // namespace sabci::study
