#pragma once
// One run of a study driven from the console: a study::Run (exactly what `sabci-cli run`
// drives) opened and started on a worker thread, its observer callbacks forwarded as Qt signals
// (queued to the GUI thread), and its thread-safe controls: pause, resume, abort, the one
// emergency stop, frame-stamped stimulus onsets, and the participant's stated intent in uncued
// goal-selection runs. The runner never touches the engine or a device: servo states and camera
// frames come from the run's device monitor.
#include <QImage>
#include <QObject>
#include <QString>
#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "sabci/protocol/session_ports.hpp"
#include "sabci/robot/arm.hpp"
#include "sabci/robot/servo_bus.hpp"
#include "sabci/study/job.hpp"
#include "sabci/study/run.hpp"
#include "sabci/vision/locator.hpp"

namespace sabci::ui {

struct RunRequest {
  QString protocol_file, rig_file, model_file, root;
  QString participant = "01";
  int session = 1;
  int run = 0;  // 0: the next free run
  std::uint64_t seed = 1;
  double rate = 1.0;  // 0: as fast as possible (simulated time); 1: real time; > 1 faster rehearsal
  bool freeze_adaptation = false;  // an adaptive model decides as trained
};

// What the views need to know when a run starts.
struct RunStarted {
  QString protocol;
  Bci bci = Bci::kAny;
  int trials = 0;
  double planned_s = 0;
  double rate = 1;  // 0: simulated time
  eeg::StreamInfo eeg;
  bool has_robot = false;
  std::shared_ptr<const kinematics::ArmModel> model;  // a copy of the station's arm model
  std::optional<Eigen::Vector3d> target_mm;           // process control
  Eigen::Vector3d home_mm = robot::Arm::homeMm();
  std::vector<protocol::ParticipantPane> participant_view{protocol::ParticipantPane::kStimulus};
  bool camera_sees_robot = false;
  bool participant_coordinates = false;  // the protocol lets the participant's panes print mm
  std::optional<rig::PhotodiodePatch> photodiode_patch;  // the rig has a photodiode: draw its patch
};

struct CameraSnapshot {
  QImage raw, top;               // RGB
  vision::LocateResult located;  // without its images
  double fps = 0;                // grabs per wall second
};

// The health of the run's devices as the device monitor judged it (study/device_health).
struct DeviceHealthSnapshot {
  study::Verdict robot, camera, eeg;  // the lights, with their reasons
  bool has_robot = false, has_camera = false;
  double eeg_rate = 0;  // samples per second of session time
  std::vector<eeg::ChannelQuality> eeg_quality;
};

struct Progress {
  int trial = 0, trials = 0;
  double remaining_s = 0, total_s = 0, session_s = 0;
  QString phase;
};

class SessionRunner : public QObject {
  Q_OBJECT
 public:
  explicit SessionRunner(QObject* parent = nullptr);
  ~SessionRunner() override;  // aborts a run in progress and waits for it

  // The console's one current job: the run holds it while it is open (its stop reaches the run
  // from every window). Without one the runner has its own.
  void setJobSlot(std::shared_ptr<study::JobSlot> jobs) { jobs_ = std::move(jobs); }
  // Starts a run on the worker thread; false (with `error`) if one is running, or another job.
  bool start(const RunRequest& r, QString* error = nullptr);
  bool running() const { return running_.load(); }
  void pause();
  void resume();
  void abort();
  // Halts the arm at once (every later command refused), holds it, and pauses the session.
  void emergencyStop();
  void releaseStop();
  bool stopEngaged() const;
  // The participant window showed the frame of `event_id` now.
  void reportDisplayed(std::int64_t event_id);
  // The answer to intentRequested().
  void answerIntent(const QString& cls);
  Progress progress() const;
  double sessionNow() const;  // session seconds, or -1 when no run is going
  // Tests that inject faults into the simulated devices (study::Run::devicesForTesting).
  std::shared_ptr<study::Run> runForTesting() const;

 signals:
  void started(const sabci::ui::RunStarted& info);
  void sessionEvent(const sabci::protocol::SessionEvent& e);
  void eegChunk(std::shared_ptr<const sabci::eeg::EegChunk> chunk);
  void decision(const sabci::protocol::TrialDecision& d);
  void action(const sabci::protocol::ActionReport& a);
  void armCommand(const sabci::robot::ArmCommand& c);
  void servoStates(const std::vector<sabci::robot::ServoState>& states, const sabci::robot::BusCounters& counters,
                   bool stop_engaged);
  void joints(const sabci::kinematics::ArmAngles& q);  // read back from the servos
  void cameraSnapshot(const sabci::ui::CameraSnapshot& s);
  void deviceHealth(const sabci::ui::DeviceHealthSnapshot& h);
  void intentRequested(int trial);
  void finished(std::shared_ptr<const sabci::study::RunOutcome> outcome);
  void failed(const QString& error);
  void stopChanged(bool engaged);

 private:
  class Bridge;
  void work(study::RunConfig config);

  RunRequest request_;
  std::thread worker_;
  std::atomic<bool> running_{false};
  std::unique_ptr<Bridge> bridge_;
  mutable std::mutex mutex_;  // guards run_ (set once open, cleared when the run is over)
  std::shared_ptr<study::Run> run_;
  std::shared_ptr<study::JobSlot> jobs_ = std::make_shared<study::JobSlot>();
  bool abort_requested_ = false;  // an abort before the run was open
};

}  // namespace sabci::ui
