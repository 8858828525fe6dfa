#pragma once
// The experimenter's main window (the paper's Figure 10, and more): session set-up and run
// control with progress, device status (EEG with per-channel quality, robot, camera, stimulus
// display), the large emergency stop (also Esc and Space), and the views: Live (EEG scope,
// camera, robot), Decisions, Training, Results, Log. It owns the participant's stimulus window
// and the SessionRunner that runs study::runProtocol; nothing here computes what core does.
#include <QMainWindow>
#include <memory>
#include <optional>

#include "sabci/rig/rig.hpp"
#include "sabci/study/job.hpp"
#include "sabci/ui/session_runner.hpp"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTabWidget;

namespace sabci::ui {

class CameraView;
class DecisionsView;
class DeviceStatusPanel;
class EegQualityView;
class EegScope;
class LogView;
class ParticipantWindow;
class ResultsView;
class RobotView;
class SessionSetupForm;
class TrainingView;

class GeometryCheckDialog;
class MontageCheckDialog;
class TimingCheckDialog;

class ExperimenterWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit ExperimenterWindow(QWidget* parent = nullptr);
  ~ExperimenterWindow() override;
  // Loads a rig; on a bad file the error is shown (log, device panel, dialog unless
  // `quiet`), and the rig in use, if any, stays as it was. Returns whether it loaded.
  bool loadRig(const QString& path, bool quiet = false);
  const std::optional<rig::Rig>& rig() const { return rig_; }
  QString lastError() const { return last_error_; }
  // Starts a run as the form says; false with the reason shown (and in lastError()).
  bool startRun();
  void togglePause();
  void abortRun();
  // The one emergency stop of the console's current job (a run, the geometry check, training),
  // whichever window started it: the arm held at once.
  void emergencyStop();
  void releaseStop();
  const std::shared_ptr<study::JobSlot>& jobs() const { return jobs_; }
  // The arm geometry check (HACKING.md, "Measuring the arm") on the rig's arm; refused during a
  // run. Returns the dialog shown (owned by the window), or nullptr with the reason shown.
  GeometryCheckDialog* checkGeometry();
  // File > Check the montage: the rig's EEG read and judged before a session (not during a run).
  MontageCheckDialog* checkMontage();
  // File > Check the timing: the photodiode and sound self-test (not during a run).
  TimingCheckDialog* checkTiming();
  void setQuiet(bool q) { quiet_ = q; }  // no dialogs (tests, --quit-after)

  SessionSetupForm* setupForm() const { return setup_; }
  DeviceStatusPanel* devices() const { return devices_; }
  ParticipantWindow* participant() const { return participant_.get(); }
  SessionRunner* runner() const { return runner_; }
  EegScope* scope() const { return scope_; }
  EegQualityView* quality() const { return quality_; }
  CameraView* camera() const { return camera_; }
  RobotView* robot() const { return robot_; }
  DecisionsView* decisions() const { return decisions_; }
  TrainingView* training() const { return training_; }
  ResultsView* results() const { return results_; }
  QTabWidget* tabs() const { return tabs_; }
  QLabel* participantThumbnail() const { return participant_thumb_; }
  QString progressText() const;
  int progressValue() const;
  QPushButton* startButton() const { return start_; }
  QPushButton* stopButton() const { return estop_; }
  // Each view's widget by name (Live, Scope, Camera, Robot, Decisions, Training, Results), for
  // screenshots.
  QWidget* view(const QString& name) const;

 signals:
  void runFinished(bool ok);

 protected:
  // Closing while a run is going asks first; the run is then aborted with its files closed.
  void closeEvent(QCloseEvent* e) override;
  void showEvent(QShowEvent* e) override;  // the first show: frame and all inside the screen

 private:
  // A check dialog may open: no run, a rig, no other job; else the reason shown under `title`.
  bool mayOpenCheck(const QString& title, const QString& during_run);
  void showDevices();
  void onStarted(const RunStarted& info);
  void onFinished(std::shared_ptr<const study::RunOutcome> o);
  void onFailed(const QString& error);
  void showProgress();
  void showEegHealth(const DeviceHealthSnapshot& h);
  void showError(const QString& title, const QString& text);
  void setRunning(bool on);
  void showParticipantThumbnail();

  SessionSetupForm* setup_;
  DeviceStatusPanel* devices_;
  EegQualityView* quality_;
  LogView* log_;
  std::unique_ptr<ParticipantWindow> participant_;
  SessionRunner* runner_;
  EegScope* scope_;
  CameraView* camera_;
  RobotView* robot_;
  DecisionsView* decisions_;
  TrainingView* training_;
  ResultsView* results_;
  QTabWidget* tabs_;
  QWidget* live_;
  QPushButton *start_, *pause_, *abort_, *estop_, *release_;
  bool fitted_ = false;
  QProgressBar* progress_;
  QLabel* phase_;
  QDoubleSpinBox *scale_, *timebase_;
  QCheckBox* filter_;
  QLabel* participant_thumb_;
  std::optional<rig::Rig> rig_;
  std::shared_ptr<study::JobSlot> jobs_ = std::make_shared<study::JobSlot>();
  QString last_error_;
  QString servo_summary_;  // the last servo states, in words
  RunStarted info_;
  bool quiet_ = false, paused_ = false;
};

}  // namespace sabci::ui
