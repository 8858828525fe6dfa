#pragma once
// One run of a study as one object (docs/architecture.md, module `study`): `sabci-cli run` and the
// console's Start are thin fronts over it. open() loads the files and opens the rig's devices;
// start() runs the protocol's timeline on the calling thread (a VirtualClock at --speed max,
// the wall clock at --speed 1) with the model's online decoder, the BCI's controller, the
// simulated participant's behaviour (on a simulated rig), the recorder writing the BIDS-EEG
// files and the device monitor. Every control is thread-safe and may come from any thread
// while start() runs: pause, resume, abort, the one emergency stop, intent answers, displayed
// stimulus onsets, progress snapshots. Observers are told everything on the run's thread.
#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sabci/analysis/performance.hpp"
#include "sabci/analysis/timing.hpp"
#include "sabci/protocol/session_engine.hpp"
#include "sabci/rig/rig.hpp"
#include "sabci/robot/arm.hpp"
#include "sabci/session/recorder.hpp"
#include "sabci/study/device_monitor.hpp"
#include "sabci/study/job.hpp"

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
  // false: no epoch rejected, whatever the model's artefact gate (its potato off; its EOG
  // regression stays, its classifier was trained on the regressed signal)
  bool artefact_gate = true;
  // true: a model that adapts (decode/adaptation.hpp) does not (its adaptation off)
  bool freeze_adaptation = false;
  bool expect_displayed = false;
  // the timing self-test's own run (study::TimingCheck): not refused by a rig that requires a check
  bool timing_check = false;
  bool lsl_markers = false;  // publish sabci-markers and sabci-decisions
  bool lsl_eeg = false;      // and the EEG the session reads, as sabci-eeg
  // Uncued goal-selection with a real participant: the front end answers
  // RunObserver::onIntentRequested through Run::answerIntent (a simulated one answers itself).
  bool answers_intents = false;
  MonitorSettings monitor;  // device snapshots for a console
};

// What a front end needs to know once the run is open.
struct RunInfo {
  std::string protocol;
  Bci bci = Bci::kAny;
  int run = 0;
  int trials = 0;
  double planned_s = 0;
  Speed speed = Speed::kMax;
  double rate = 1;
  eeg::StreamInfo eeg;
  std::string rig;
  bool has_robot = false;
  const kinematics::ArmModel* model = nullptr;  // with a robot; lives as long as the Run
  std::optional<Eigen::Vector3d> target_mm;     // process control
  Eigen::Vector3d home_mm = robot::Arm::homeMm();
  // The participant's screen (protocol `participant_view`), and whether its robot pane is the
  // live camera (rig `vision.sees_robot`) rather than the arm drawn from the URDF.
  std::vector<protocol::ParticipantPane> participant_view{protocol::ParticipantPane::kStimulus};
  bool participant_coordinates = false;  // protocol `participant_coordinates`
  bool camera_sees_robot = false;
  // the rig's photodiode patch (sensors.patch) when it names a photodiode: the participant window
  // draws it white on each stimulus onset's frame (docs/timing.md)
  std::optional<rig::PhotodiodePatch> photodiode_patch;
};

class RunObserver : public protocol::SessionObserver {
 public:
  // The question of an uncued goal-selection trial is open: answer with Run::answerIntent.
  virtual void onIntentRequested(int /*trial*/) {}
  // Every command sent to the arm (on the thread that sent it: a stop may come from any thread).
  virtual void onArmCommand(const robot::ArmCommand&) {}
  virtual void onStopChanged(bool /*engaged*/) {}
  virtual void onDevices(const DeviceSnapshot&) {}
};

struct Progress {
  int trial = 0, trials = 0;
  double remaining_s = 0, total_s = 0, session_s = 0;
  protocol::Phase phase = protocol::Phase::kIdle;
  bool stop_engaged = false;
  int intent_question = 0;  // the trial whose intent is asked, or 0
};

struct RunOutcome {
  std::string protocol;
  Bci bci = Bci::kAny;
  int run = 0;
  int trials = 0;
  bool aborted = false;
  analysis::RunPerformance performance;
  session::RecordedFiles files;
  double virtual_s = 0, wall_s = 0;
  std::vector<protocol::TrialDecision> decisions;
  std::vector<protocol::ActionReport> actions;
  // a rig with sensors: the run measured itself (analysis::measureRecording), or why it could not
  std::optional<analysis::RecordingTiming> timing;
  std::optional<Error> timing_error;
};

class Run final : public Job {
 public:
  // Throws LoadError (file:line: field) for bad protocol, rig or model files before anything
  // opens; refusals (a real device at --speed max, no one to ask the intent) and device
  // failures are errors.
  static Result<std::unique_ptr<Run>> open(const RunConfig& config);
  ~Run() override;
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  const RunInfo& info() const { return info_; }
  void addObserver(RunObserver* o);  // before start()

  // Runs the whole run on the calling thread; returns when it is finished or aborted. Once.
  Result<RunOutcome> start();

  // Thread-safe, from any thread, before, during or after start().
  void pause();
  Status resume();  // refused while the emergency stop is engaged
  void abort() override;
  // The one emergency stop: the arm's latch engaged and every servo held (robot::Arm), the
  // session paused at the trial boundary. releaseStop() frees the arm; resume() goes on.
  void emergencyStop() override;
  void releaseStop() override;
  bool stopEngaged() const override;
  JobKind kind() const override { return JobKind::kRun; }
  bool movesArm() const override { return info_.has_robot; }
  JobProgress jobProgress() const override;  // trials
  void answerIntent(int trial, std::optional<MiClass> cls);
  void reportDisplayed(std::int64_t event_id);  // the stimulus frame was shown now
  Progress progress() const;
  double sessionNow() const;  // session seconds (negative before start)
  std::int64_t faults() const;  // device faults escalated by the failure policy

  // For tests and tools that inject faults into simulated devices; front ends never use it.
  station::Station& devicesForTesting();

 private:
  struct Parts;
  explicit Run(std::unique_ptr<Parts> parts);
  std::unique_ptr<Parts> p_;
  RunInfo info_;
  std::atomic<bool> started_{false}, running_{false};
};


}  // namespace sabci::study
