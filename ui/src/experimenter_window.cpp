#include "sabci/ui/experimenter_window.hpp"

#include "vocabulary_text.hpp"

#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPixmap>
#include <QMenuBar>

#include "sabci/ui/geometry_check_dialog.hpp"
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QShortcut>
#include <QScreen>
#include <algorithm>
#include <QScrollArea>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>
#include <filesystem>

#include "sabci/common/load_error.hpp"
#include "sabci/common/log.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/kinematics/arm_model.hpp"
#include "sabci/station/station.hpp"
#include "sabci/ui/camera_view.hpp"
#include "sabci/ui/colour_calibration_dialog.hpp"
#include "sabci/ui/decisions_view.hpp"
#include "sabci/ui/device_status_panel.hpp"
#include "sabci/ui/eeg_quality_view.hpp"
#include "sabci/ui/montage_check_dialog.hpp"
#include "sabci/ui/timing_check_dialog.hpp"
#include "sabci/ui/eeg_scope.hpp"
#include "sabci/ui/log_view.hpp"
#include "sabci/ui/participant_window.hpp"
#include "sabci/ui/results_view.hpp"
#include "sabci/ui/robot_view.hpp"
#include "sabci/ui/session_setup_form.hpp"
#include "sabci/ui/training_view.hpp"

namespace sabci::ui {

namespace {
DeviceState toState(study::Health h) {
  switch (h) {
    case study::Health::kOk:
      return DeviceState::kOk;
    case study::Health::kWarning:
      return DeviceState::kWarning;
    case study::Health::kError:
      return DeviceState::kError;
  }
  return DeviceState::kIdle;
}
}  // namespace

namespace {

QString minutes(double s) {
  const int t = static_cast<int>(std::max(0.0, s) + 0.5);
  return QString("%1:%2").arg(t / 60).arg(t % 60, 2, 10, QChar('0'));
}

}  // namespace

ExperimenterWindow::ExperimenterWindow(QWidget* parent)
    : QMainWindow(parent),
      setup_(new SessionSetupForm),
      devices_(new DeviceStatusPanel),
      quality_(new EegQualityView),
      log_(new LogView),
      participant_(std::make_unique<ParticipantWindow>()),
      runner_(new SessionRunner(this)),
      scope_(new EegScope),
      camera_(new CameraView),
      robot_(new RobotView),
      decisions_(new DecisionsView),
      training_(new TrainingView),
      results_(new ResultsView),
      tabs_(new QTabWidget),
      live_(new QWidget),
      start_(new QPushButton(tr("Start"))),
      pause_(new QPushButton(tr("Pause"))),
      abort_(new QPushButton(tr("Abort"))),
      estop_(new QPushButton(tr("EMERGENCY STOP\n(Esc / Space)"))),
      release_(new QPushButton(tr("Release stop"))),
      progress_(new QProgressBar),
      phase_(new QLabel(tr("idle"))),
      scale_(new QDoubleSpinBox),
      timebase_(new QDoubleSpinBox),
      filter_(new QCheckBox(tr("filter 1-40 Hz + notch"))),
      participant_thumb_(new QLabel) {
  setWindowTitle(tr("sabci — experimenter"));
  runner_->setJobSlot(jobs_);  // one current job: every stop reaches it
  training_->setJobSlot(jobs_);

  // left: set-up, the participant's screen, devices (these scroll on a small screen), then pinned
  // below them the run controls and the emergency stop, always on screen (1366 x 768 and up).
  auto* scrolled = new QWidget;
  auto* col = new QVBoxLayout(scrolled);
  col->setContentsMargins(4, 4, 4, 4);
  col->addWidget(setup_);
  // what the participant sees, as a thumbnail (their window may be on another screen)
  auto* seen = new QGroupBox(tr("Participant's screen"));
  auto* sv0 = new QVBoxLayout(seen);
  participant_thumb_->setMinimumSize(288, 162);
  participant_thumb_->setAlignment(Qt::AlignCenter);
  participant_thumb_->setStyleSheet("background:black");
  sv0->addWidget(participant_thumb_);
  col->addWidget(seen);
  auto* dev_box = new QWidget;
  auto* dv = new QVBoxLayout(dev_box);
  dv->setContentsMargins(0, 0, 0, 0);
  dv->addWidget(devices_);
  auto* qbox = new QGroupBox(tr("EEG signal quality (last second)"));
  auto* qv = new QVBoxLayout(qbox);
  qv->addWidget(quality_);
  dv->addWidget(qbox);
  col->addWidget(dev_box);
  col->addStretch(1);
  auto* scroll = new QScrollArea;
  scroll->setWidget(scrolled);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);

  auto* left = new QWidget;
  auto* lcol = new QVBoxLayout(left);
  lcol->setContentsMargins(0, 0, 0, 0);
  lcol->addWidget(scroll, 1);
  auto* pinned = new QWidget;
  auto* pcol = new QVBoxLayout(pinned);
  pcol->setContentsMargins(4, 0, 4, 4);
  auto* control = new QGroupBox(tr("Run"));
  auto* cv = new QVBoxLayout(control);
  auto* buttons = new QHBoxLayout;
  for (auto* b : {start_, pause_, abort_}) buttons->addWidget(b);
  cv->addLayout(buttons);
  progress_->setRange(0, 1000);
  progress_->setValue(0);
  progress_->setFormat(tr("no run"));
  cv->addWidget(progress_);
  phase_->setWordWrap(true);
  cv->addWidget(phase_);
  pcol->addWidget(control);
  estop_->setMinimumHeight(72);
  estop_->setStyleSheet(
      "QPushButton{background:#c62828;color:white;font-weight:bold;font-size:16pt;border-radius:8px}"
      "QPushButton:pressed{background:#8e0000}");
  estop_->setFocusPolicy(Qt::NoFocus);
  pcol->addWidget(estop_);
  release_->setEnabled(false);
  pcol->addWidget(release_);
  lcol->addWidget(pinned, 0);
  left->setMinimumWidth(400);
  left->setMaximumWidth(520);

  // the Live view: scope over camera and robot
  auto* scope_box = new QWidget;
  auto* sv = new QVBoxLayout(scope_box);
  sv->setContentsMargins(0, 0, 0, 0);
  auto* scope_bar = new QHBoxLayout;
  scale_->setRange(5, 2000);
  scale_->setValue(scope_->scaleUv());
  scale_->setSuffix(tr(" µV/channel"));
  timebase_->setRange(1, EegScope::kMaxTimeBaseS);
  timebase_->setValue(scope_->timeBaseS());
  timebase_->setSuffix(tr(" s"));
  filter_->setChecked(scope_->filtered());
  scope_bar->addWidget(new QLabel(tr("<b>EEG</b>  scale")));
  scope_bar->addWidget(scale_);
  scope_bar->addWidget(new QLabel(tr("time base")));
  scope_bar->addWidget(timebase_);
  scope_bar->addWidget(filter_);
  scope_bar->addStretch(1);
  sv->addLayout(scope_bar);
  sv->addWidget(scope_, 1);
  auto* lower = new QSplitter(Qt::Horizontal);
  lower->addWidget(camera_);
  lower->addWidget(robot_);
  lower->setStretchFactor(0, 1);
  lower->setStretchFactor(1, 1);
  robot_->setMinimumWidth(320);
  auto* live_split = new QSplitter(Qt::Vertical);
  live_split->addWidget(scope_box);
  live_split->addWidget(lower);
  live_split->setStretchFactor(0, 1);
  live_split->setStretchFactor(1, 1);
  auto* lv = new QVBoxLayout(live_);
  lv->setContentsMargins(0, 0, 0, 0);
  lv->addWidget(live_split);
  tabs_->addTab(live_, tr("Live"));
  tabs_->addTab(decisions_, tr("Decisions"));
  tabs_->addTab(training_, tr("Training"));
  tabs_->addTab(results_, tr("Results"));
  tabs_->addTab(log_, tr("Log"));

  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(left);
  split->addWidget(tabs_);
  split->setStretchFactor(0, 0);
  split->setStretchFactor(1, 1);
  setCentralWidget(split);
  // As large as the screen allows, never larger (a laptop's 1366 x 768 included).
  const QRect avail = screen() ? screen()->availableGeometry() : QRect(0, 0, 1600, 1000);
  resize(std::min(1920, avail.width()), std::min(1200, avail.height()));

  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("Open &rig…"), setup_, &SessionSetupForm::chooseRig);
  file->addAction(tr("Open &protocol…"), this, [this] {
    const QString f = QFileDialog::getOpenFileName(
        this, tr("Open protocol"), QString::fromStdString(paths::protocolsDir().string()), tr("Protocol (*.yaml)"));
    if (!f.isEmpty()) setup_->addProtocolFile(f);
  });
  file->addSeparator();
  file->addAction(tr("Check the &montage (EEG)…"), this, &ExperimenterWindow::checkMontage);
  file->addAction(tr("Check the &timing (photodiode, sound)…"), this, &ExperimenterWindow::checkTiming);
  file->addAction(tr("Check the arm's &geometry…"), this, &ExperimenterWindow::checkGeometry);
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, qApp, &QApplication::quit);
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About sabci"), this, [this] {
    QMessageBox::about(this, tr("About sabci"),
                       tr("<b>sabci %1</b><p>Experiment console for a semi-autonomous motor-imagery BCI "
                          "driving a robot arm.</p>")
                           .arg(QString::fromStdString(paths::version())));
  });
  statusBar()->showMessage(tr("sabci %1").arg(QString::fromStdString(paths::version())));

  // controls
  connect(setup_, &SessionSetupForm::rigChosen, this, [this](const QString& path) {
    if (!path.isEmpty()) loadRig(path);
  });
  connect(start_, &QPushButton::clicked, this, [this] { startRun(); });
  connect(pause_, &QPushButton::clicked, this, &ExperimenterWindow::togglePause);
  connect(abort_, &QPushButton::clicked, this, &ExperimenterWindow::abortRun);
  connect(estop_, &QPushButton::clicked, this, &ExperimenterWindow::emergencyStop);
  connect(release_, &QPushButton::clicked, this, &ExperimenterWindow::releaseStop);
  for (const auto key : {Qt::Key_Escape, Qt::Key_Space}) {
    auto* sc = new QShortcut(QKeySequence(key), this);
    sc->setContext(Qt::ApplicationShortcut);  // also from the participant's window
    connect(sc, &QShortcut::activated, this, &ExperimenterWindow::emergencyStop);
  }
  connect(scale_, &QDoubleSpinBox::valueChanged, scope_, &EegScope::setScaleUv);
  connect(timebase_, &QDoubleSpinBox::valueChanged, scope_, &EegScope::setTimeBaseS);
  connect(filter_, &QCheckBox::toggled, scope_, &EegScope::setFiltered);
  connect(camera_, &CameraView::calibrateRequested, this, [this] {
    if (camera_->last().raw.isNull() || !rig_) {
      showError(tr("Colour calibration"), tr("Calibration needs a camera frame: start a run that uses the camera."));
      return;
    }
    auto* d = new ColourCalibrationDialog(camera_->last().raw, QString::fromStdString(rig_->file.string()), this);
    d->setAttribute(Qt::WA_DeleteOnClose);
    connect(d, &QDialog::accepted, this, [this] { loadRig(QString::fromStdString(rig_->file.string()), true); });
    d->open();
  });
  connect(training_, &TrainingView::modelSaved, setup_, &SessionSetupForm::setModelPath);
  connect(decisions_, &DecisionsView::intentGiven, runner_, &SessionRunner::answerIntent);

  // the session
  connect(runner_, &SessionRunner::started, this, &ExperimenterWindow::onStarted);
  connect(runner_, &SessionRunner::sessionEvent, this, [this](const protocol::SessionEvent& e) {
    participant_->present(e, info_.rate);
    QString label;
    if (e.type == EventType::kStimulus)
      label = nameText(e.cue);
    else if (e.type == EventType::kCross)
      label = "+";
    else if (e.type == EventType::kBeep)
      label = "beep";
    else if (e.type == EventType::kDecision)
      label = "=" + QString::fromStdString(e.value);
    else if (e.type == EventType::kPause || e.type == EventType::kResume || e.type == EventType::kAbort)
      label = nameText(e.type);
    if (!label.isEmpty())
      scope_->addMarker(static_cast<std::int64_t>(std::llround(e.onset_s * info_.eeg.sampling_rate_hz)), label);
  });
  connect(runner_, &SessionRunner::eegChunk, this,
          [this](std::shared_ptr<const eeg::EegChunk> c) { scope_->append(*c); });
  connect(runner_, &SessionRunner::decision, decisions_, &DecisionsView::addDecision);
  connect(runner_, &SessionRunner::action, this, [this](const protocol::ActionReport& a) {
    decisions_->addAction(a);
    if (a.axis_after) {
      const QString axis = QString::fromUtf8(name(*a.axis_after).data(), static_cast<qsizetype>(name(*a.axis_after).size()));
      robot_->drawing()->setAxis(axis);
      participant_->setAxis(axis);
    }
  });
  connect(runner_, &SessionRunner::joints, robot_->drawing(), &ArmDrawing::setJoints);
  connect(runner_, &SessionRunner::joints, participant_->arm(), &ArmDrawing::setJoints);
  connect(runner_, &SessionRunner::servoStates, this,
          [this](const std::vector<robot::ServoState>& s, const robot::BusCounters& c, bool stop) {
            robot_->showServos(s, c, stop);
            const study::ServoSummary sum = study::summarise(s);
            servo_summary_ = tr("%1 servos, torque on %2, max load %3 %, max %4 °C, %5 with errors, %6 bad packets")
                                 .arg(sum.servos)
                                 .arg(sum.torque_on)
                                 .arg(sum.max_load / 10.0, 0, 'f', 1)
                                 .arg(sum.max_temperature_c)
                                 .arg(sum.with_errors)
                                 .arg(c.checksum_errors);
          });
  connect(runner_, &SessionRunner::cameraSnapshot, this, [this](const CameraSnapshot& s) {
    camera_->showSnapshot(s);
    participant_->showSnapshot(s);
    std::vector<std::pair<QString, Eigen::Vector2d>> items;
    if (s.located.disk.found) items.push_back({"disk", s.located.disk.robot_mm});
    if (s.located.red.found) items.push_back({"red", s.located.red.robot_mm});
    if (s.located.green.found) items.push_back({"green", s.located.green.robot_mm});
    robot_->drawing()->setItems(items);
  });
  connect(runner_, &SessionRunner::intentRequested, this, [this](int trial) {
    decisions_->askIntent(trial);
    tabs_->setCurrentWidget(decisions_);
    statusBar()->showMessage(tr("Trial %1: enter the participant's intended class").arg(trial));
  });
  connect(runner_, &SessionRunner::finished, this, &ExperimenterWindow::onFinished);
  connect(runner_, &SessionRunner::failed, this, &ExperimenterWindow::onFailed);
  connect(runner_, &SessionRunner::stopChanged, this, [this](bool on) {
    release_->setEnabled(on);
    robot_->drawing()->setStopped(on);
    participant_->arm()->setStopped(on);
    if (on) statusBar()->showMessage(tr("EMERGENCY STOP: the arm is halted and the session paused"));
  });
  participant_->setSessionClock([this] { return runner_->sessionNow(); });
  connect(participant_.get(), &ParticipantWindow::displayed, this,
          [this](std::int64_t id, double) { runner_->reportDisplayed(id); });
  connect(participant_.get(), &ParticipantWindow::statsChanged, this, [this] {
    const auto* p = participant_.get();
    devices_->setDevice(
        tr("Display"), tr("screen %1").arg(rig_ ? rig_->participant_screen : 0),
        toState(study::displayVerdict(p->droppedFrames()).health),
        tr("%1 Hz; %2 onsets stamped, %3 dropped frames, last onset %4 ms after the software time; %5 beeps")
            .arg(p->refreshHz(), 0, 'f', 0)
            .arg(p->framesStamped())
            .arg(p->droppedFrames())
            .arg(p->lastLatencyMs(), 0, 'f', 1)
            .arg(p->beeps()));
  });
  auto* progress_timer = new QTimer(this);
  progress_timer->setInterval(250);
  connect(progress_timer, &QTimer::timeout, this, &ExperimenterWindow::showProgress);
  auto* thumb_timer = new QTimer(this);
  thumb_timer->setInterval(1000);  // rendered small, once a second: no load on the stimulus frames
  connect(thumb_timer, &QTimer::timeout, this, &ExperimenterWindow::showParticipantThumbnail);
  thumb_timer->start();
  progress_timer->start();
  connect(runner_, &SessionRunner::deviceHealth, this, &ExperimenterWindow::showEegHealth);
  setRunning(false);
}

ExperimenterWindow::~ExperimenterWindow() {
  runner_->abort();
  // the runner's destructor joins its worker; the participant window goes with us
}

void ExperimenterWindow::showEvent(QShowEvent* e) {
  QMainWindow::showEvent(e);
  if (fitted_) return;
  fitted_ = true;
  const QScreen* s = screen();
  if (!s) return;
  // The frame (title bar, borders) is known once shown: the whole of it inside the screen.
  const QRect avail = s->availableGeometry(), frame = frameGeometry(), inner = geometry();
  const int dw = frame.width() - inner.width(), dh = frame.height() - inner.height();
  const int w = std::min(inner.width(), avail.width() - dw), h = std::min(inner.height(), avail.height() - dh);
  if (w != inner.width() || h != inner.height()) resize(w, h);
  const QRect now = frameGeometry();
  move(std::clamp(now.left(), avail.left(), std::max(avail.left(), avail.right() + 1 - now.width())),
       std::clamp(now.top(), avail.top(), std::max(avail.top(), avail.bottom() + 1 - now.height())));
}

void ExperimenterWindow::closeEvent(QCloseEvent* e) {
  if (runner_->running() && !quiet_ &&
      QMessageBox::question(this, tr("Quit sabci"),
                            tr("A run is going. Abort it (the recording is closed and kept) and quit?")) !=
          QMessageBox::Yes) {
    e->ignore();
    return;
  }
  runner_->abort();
  participant_->close();
  e->accept();
}

QWidget* ExperimenterWindow::view(const QString& name) const {
  if (name == "Live") return live_;
  if (name == "Scope") return scope_->parentWidget();
  if (name == "Camera") return camera_;
  if (name == "Robot") return robot_;
  if (name == "Decisions") return decisions_;
  if (name == "Training") return training_;
  if (name == "Results") return results_;
  return nullptr;
}

void ExperimenterWindow::showError(const QString& title, const QString& text) {
  last_error_ = text;
  log::error("console", text.toStdString());
  statusBar()->showMessage(text);
  if (quiet_) return;
  auto* box = new QMessageBox(QMessageBox::Critical, title, text, QMessageBox::Ok, this);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

bool ExperimenterWindow::loadRig(const QString& path, bool quiet) {
  try {
    rig::Rig r = rig::loadRig(path.toStdString());
    rig_ = std::move(r);
    last_error_.clear();
    setup_->setRigPath(path);
    log::info("console", "rig '", rig_->name, "' loaded from ", path.toStdString());
    showDevices();
    statusBar()->showMessage(tr("Rig: %1").arg(QString::fromStdString(rig_->name)));
    return true;
  } catch (const LoadError& e) {
    last_error_ = QString::fromStdString(e.what());
    log::error("console", e.what());
    if (!rig_) devices_->setDevice(tr("Rig"), QFileInfo(path).fileName(), DeviceState::kError, last_error_);
    statusBar()->showMessage(last_error_);
    if (!quiet && !quiet_) {
      auto* box = new QMessageBox(QMessageBox::Critical, tr("Rig not loaded"), last_error_, QMessageBox::Ok, this);
      box->setAttribute(Qt::WA_DeleteOnClose);
      box->open();
    }
    return false;
  }
}

void ExperimenterWindow::showDevices() {
  const rig::Rig& r = *rig_;
  devices_->setDevice(tr("Rig"), QFileInfo(QString::fromStdString(r.file.string())).fileName(), DeviceState::kOk,
                      QString::fromStdString(r.name));
  auto describe = [&](const QString& device, const rig::DeviceSpec& d, const QString& sim_text) {
    if (d.isSimulated()) {
      devices_->setDevice(device, QString::fromStdString(d.text), DeviceState::kIdle, sim_text);
      return;
    }
    if (const auto missing = station::Station::missing(d)) {  // core's check, not the console's
      devices_->setDevice(device, QString::fromStdString(d.text), DeviceState::kError, QString::fromStdString(*missing));
    } else {
      devices_->setDevice(device, QString::fromStdString(d.text), DeviceState::kIdle,
                          tr("not connected (opened by Start)"));
    }
  };
  describe(
      tr("EEG"), r.eeg,
      tr("simulated participant '%1', %2 channels").arg(QString::fromStdString(r.sim_profile)).arg(r.montage.size()));
  describe(tr("Robot"), r.robot, tr("simulated AX-18A servo bus, %1 servos").arg(r.servos.size()));
  describe(tr("Camera"), r.camera, tr("simulated table scene"));
  try {
    const auto arm = kinematics::ArmModel::fromUrdfFile(r.urdf);
    const auto& g = arm.cga();
    devices_->setDevice(tr("Arm model"), QString::fromStdString(r.urdf.filename().string()), DeviceState::kOk,
                        tr("%1: upper arm %2 mm, forearm %3 mm, reach %4 mm")
                            .arg(QString::fromStdString(arm.name()))
                            .arg(g.l3_mm, 0, 'f', 0)
                            .arg(g.l4_mm, 0, 'f', 0)
                            .arg(g.l3_mm + g.l4_mm, 0, 'f', 0));
    auto model = std::make_shared<const kinematics::ArmModel>(arm);
    robot_->drawing()->setModel(model);
    participant_->arm()->setModel(model);
  } catch (const LoadError& e) {
    devices_->setDevice(tr("Arm model"), QString::fromStdString(r.urdf.filename().string()), DeviceState::kError,
                        QString::fromStdString(e.what()));
    log::error("console", e.what());
  }
}

void ExperimenterWindow::showParticipantThumbnail() {
  if (!participant_->isVisible()) return;
  participant_thumb_->setPixmap(QPixmap::fromImage(participant_->thumbnail(participant_thumb_->width() - 4)));
}

void ExperimenterWindow::setRunning(bool on) {
  start_->setEnabled(!on);
  pause_->setEnabled(on);
  abort_->setEnabled(on);
  setup_->setEditable(!on);
  if (!on) {
    paused_ = false;
    pause_->setText(tr("Pause"));
    release_->setEnabled(false);
  }
}

bool ExperimenterWindow::mayOpenCheck(const QString& title, const QString& during_run) {
  if (runner_->running()) {
    showError(title, during_run);
    return false;
  }
  if (!rig_) {
    showError(title, tr("Open a rig first."));
    return false;
  }
  if (const auto job = jobs_->current()) {
    showError(title, tr("A %1 is going: wait until it has ended.").arg(QString::fromUtf8(study::jobKindName(job->kind()))));
    return false;
  }
  return true;
}

MontageCheckDialog* ExperimenterWindow::checkMontage() {
  if (!mayOpenCheck(tr("Montage check"), tr("The run reads the EEG: the device panel shows its quality meanwhile.")))
    return nullptr;
  auto* d = new MontageCheckDialog(*rig_, jobs_, this);
  d->setAttribute(Qt::WA_DeleteOnClose);
  if (!quiet_) d->open();
  return d;
}

TimingCheckDialog* ExperimenterWindow::checkTiming() {
  if (!mayOpenCheck(tr("Timing check"), tr("The check flashes the participant screen: wait until the run has ended.")))
    return nullptr;
  auto* d = new TimingCheckDialog(setup_->rigPath(), *rig_, setup_->dataRoot(), jobs_, participant_.get(), this);
  d->setAttribute(Qt::WA_DeleteOnClose);
  if (!quiet_) d->open();
  return d;
}

GeometryCheckDialog* ExperimenterWindow::checkGeometry() {
  if (!mayOpenCheck(tr("Arm geometry"), tr("The check moves the arm: wait until the run has ended."))) return nullptr;
  auto* d = new GeometryCheckDialog(*rig_, jobs_, this);
  d->setAttribute(Qt::WA_DeleteOnClose);
  if (!quiet_) d->open();
  return d;
}

bool ExperimenterWindow::startRun() {
  if (runner_->running()) return false;
  if (!rig_) {
    showError(tr("Cannot start"),
              tr("No rig loaded: %1").arg(last_error_.isEmpty() ? tr("open a rig file") : last_error_));
    return false;
  }
  if (!setup_->protocolValid()) {
    showError(tr("Cannot start"), tr("The protocol does not load: %1").arg(setup_->protocolSummary()));
    return false;
  }
  RunRequest r;
  r.protocol_file = setup_->protocolPath();
  r.rig_file = QString::fromStdString(rig_->file.string());
  r.model_file = setup_->modelPath();
  r.freeze_adaptation = setup_->freezeAdaptation();
  r.root = setup_->dataRoot();
  r.participant = setup_->participant();
  r.session = setup_->session();
  r.run = setup_->run();
  r.seed = setup_->seed();
  r.rate = setup_->rate();
  if (r.participant.isEmpty()) {
    showError(tr("Cannot start"), tr("Enter the participant's label."));
    return false;
  }
  if (!QDir().mkpath(r.root)) {
    showError(tr("Cannot start"), tr("Cannot create the data folder %1").arg(r.root));
    return false;
  }
  results_->setRoot(r.root);
  decisions_->clear();
  participant_->reset();
  if (!participant_->isVisible()) participant_->showOnScreen(rig_->participant_screen);
  QString error;
  if (!runner_->start(r, &error)) {
    showError(tr("Cannot start"), error);
    return false;
  }
  last_error_.clear();
  setRunning(true);
  statusBar()->showMessage(tr("Starting %1…").arg(QFileInfo(r.protocol_file).completeBaseName()));
  return true;
}

void ExperimenterWindow::onStarted(const RunStarted& info) {
  info_ = info;
  scope_->setStream(info.eeg.labels, info.eeg.sampling_rate_hz);
  const bool process = info.bci == Bci::kProcessControl;
  participant_->setPanes(info.participant_view, info.camera_sees_robot);
  participant_->setCoordinates(info.participant_coordinates);
  participant_->setPhotodiodePatch(info.photodiode_patch);
  for (ArmDrawing* d : {robot_->drawing(), participant_->arm()}) {
    if (info.model) d->setModel(info.model);  // training runs open no arm: keep the rig's
    d->setTarget(info.target_mm);
    d->setHome(info.home_mm);
  }
  robot_->drawing()->setAxis(process ? "y" : "");
  robot_->drawing()->setAxisPanel(process);  // goal selection has no axis: no empty box
  participant_->setAxis(process ? "y" : "");
  showParticipantThumbnail();
  camera_->setEnabled(info.has_robot);
  devices_->setDevice(tr("EEG"), QString::fromStdString(rig_ ? rig_->eeg.text : ""), DeviceState::kOk,
                      tr("%1 channels at %2 Hz").arg(info.eeg.channelCount()).arg(info.eeg.sampling_rate_hz));
  statusBar()->showMessage(tr("Running %1 (%2 stimuli, %3)%4")
                               .arg(info.protocol)
                               .arg(info.trials)
                               .arg(minutes(info.planned_s))
                               .arg(info.rate <= 0   ? tr(", simulated time")
                                    : info.rate != 1 ? tr(", %1 x real time").arg(info.rate)
                                                     : QString()));
}

void ExperimenterWindow::showProgress() {
  if (!runner_->running()) return;
  const Progress p = runner_->progress();
  if (p.total_s <= 0) return;
  progress_->setValue(static_cast<int>(1000 * std::clamp(1.0 - p.remaining_s / p.total_s, 0.0, 1.0)));
  progress_->setFormat(tr("trial %1 of %2 — %3 left").arg(p.trial).arg(p.trials).arg(minutes(p.remaining_s)));
  phase_->setText(tr("%1 at %2 of %3").arg(p.phase, minutes(p.session_s), minutes(p.total_s)));
}

QString ExperimenterWindow::progressText() const { return progress_->text(); }
int ExperimenterWindow::progressValue() const { return progress_->value(); }

void ExperimenterWindow::showEegHealth(const DeviceHealthSnapshot& h) {
  // every light is the run's device monitor's verdict (study/device_health), with its reason
  if (!runner_->running()) return;
  if (!h.eeg_quality.empty()) quality_->showQuality(info_.eeg.labels, h.eeg_quality);
  int bad = 0, fair = 0;
  for (const auto& q : h.eeg_quality) {
    bad += q.quality == eeg::Quality::kBad;
    fair += q.quality == eeg::Quality::kFair;
  }
  devices_->setDevice(tr("EEG"), QString::fromStdString(rig_ ? rig_->eeg.text : ""), toState(h.eeg.health),
                      tr("%1 channels, %2 samples/s received (%3 Hz nominal); %4 good, %5 fair, %6 bad")
                          .arg(info_.eeg.labels.size())
                          .arg(h.eeg_rate, 0, 'f', 0)
                          .arg(info_.eeg.sampling_rate_hz)
                          .arg(static_cast<int>(h.eeg_quality.size()) - bad - fair)
                          .arg(fair)
                          .arg(bad));
  auto because = [](const study::Verdict& v, const QString& otherwise) {
    return v.reason.empty() ? otherwise : QString::fromStdString(v.reason) + (otherwise.isEmpty() ? "" : "; " + otherwise);
  };
  if (h.has_robot)
    devices_->setDevice(tr("Robot"), QString::fromStdString(rig_ ? rig_->robot.text : ""), toState(h.robot.health),
                        because(h.robot, servo_summary_));
  if (h.has_camera)
    devices_->setDevice(tr("Camera"), QString::fromStdString(rig_ ? rig_->camera.text : ""), toState(h.camera.health),
                        because(h.camera, camera_->statusText()));
}

void ExperimenterWindow::togglePause() {
  if (!runner_->running()) return;
  if (paused_) {
    if (runner_->stopEngaged()) {
      showError(tr("Cannot resume"), tr("Release the emergency stop first."));
      return;
    }
    runner_->resume();
    paused_ = false;
    pause_->setText(tr("Pause"));
  } else {
    runner_->pause();
    paused_ = true;
    pause_->setText(tr("Resume"));
  }
}

void ExperimenterWindow::abortRun() {
  if (runner_->running()) runner_->abort();
}

void ExperimenterWindow::emergencyStop() {
  const std::shared_ptr<study::Job> job = jobs_->current();
  if (!job) {
    statusBar()->showMessage(tr("Emergency stop: no job is going (the arm is not powered by sabci)"));
    return;
  }
  job->emergencyStop();  // the arm held, on this thread, before this returns
  log::warn("console", "EMERGENCY STOP (", study::jobKindName(job->kind()), ")");
  if (job->kind() == study::JobKind::kRun) {
    paused_ = true;
    pause_->setText(tr("Resume"));
  } else {
    statusBar()->showMessage(job->movesArm() ? tr("EMERGENCY STOP: the %1 is stopped, the arm held where it is")
                                                   .arg(QString::fromUtf8(study::jobKindName(job->kind())))
                                             : tr("Stopped: the %1 is aborted").arg(QString::fromUtf8(study::jobKindName(job->kind()))));
  }
}

void ExperimenterWindow::releaseStop() {
  if (const auto job = jobs_->current()) job->releaseStop();
}

void ExperimenterWindow::onFinished(std::shared_ptr<const study::RunOutcome> o) {
  setRunning(false);
  progress_->setValue(1000);
  progress_->setFormat(o->aborted ? tr("aborted at trial %1 of %2").arg(o->decisions.size()).arg(o->trials)
                                  : tr("finished: %1 stimuli").arg(o->trials));
  phase_->setText(tr("finished in %1 s of session (%2 s wall)").arg(o->virtual_s, 0, 'f', 0).arg(o->wall_s, 0, 'f', 1));
  participant_->reset();
  results_->showRun(*o);
  results_->analyse();
  if (o->bci == Bci::kAny)
    training_->setInputs({QString::fromStdString(o->files.eeg.parent_path().parent_path().string())});
  statusBar()->showMessage(tr("Run %1 of %2 %3")
                               .arg(o->run)
                               .arg(QString::fromStdString(o->protocol))
                               .arg(o->aborted ? tr("aborted") : tr("finished")));
  emit runFinished(true);
}

void ExperimenterWindow::onFailed(const QString& error) {
  setRunning(false);
  progress_->setFormat(tr("failed"));
  participant_->reset();
  showError(tr("Run failed"), error);
  emit runFinished(false);
}

}  // namespace sabci::ui
