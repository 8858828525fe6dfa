#include "sabci/ui/session_runner.hpp"

#include <opencv2/imgproc.hpp>

#include "sabci/common/load_error.hpp"
#include "sabci/common/log.hpp"
#include "sabci/protocol/protocol.hpp"

namespace sabci::ui {

namespace {

QImage toQImage(const cv::Mat& bgr) {
  if (bgr.empty()) return {};
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return QImage(rgb.data, rgb.cols, rgb.rows, static_cast<qsizetype>(rgb.step), QImage::Format_RGB888).copy();
}

}  // namespace

// The run's observer: every callback (the run's thread) becomes a queued signal.
class SessionRunner::Bridge final : public study::RunObserver {
 public:
  explicit Bridge(SessionRunner& r) : r_(r) {}
  void onEvent(const protocol::SessionEvent& e) override { emit r_.sessionEvent(e); }
  void onEeg(const eeg::EegChunk& c) override { emit r_.eegChunk(std::make_shared<const eeg::EegChunk>(c)); }
  void onDecision(const protocol::TrialDecision& d) override { emit r_.decision(d); }
  void onAction(const protocol::ActionReport& a) override { emit r_.action(a); }
  void onIntentRequested(int trial) override {
    asked_ = trial;
    emit r_.intentRequested(trial);
  }
  // Always posted, also when the stop is sent from the GUI thread (a direct emit would overtake
  // the moves posted before it): the views hear the commands in the order they left.
  void onArmCommand(const robot::ArmCommand& c) override {
    SessionRunner* r = &r_;
    QMetaObject::invokeMethod(r, [r, c] { emit r->armCommand(c); }, Qt::QueuedConnection);
  }
  void onStopChanged(bool engaged) override { emit r_.stopChanged(engaged); }
  void onDevices(const study::DeviceSnapshot& s) override {
    DeviceHealthSnapshot h;
    h.robot = s.robot;
    h.camera = s.camera;
    h.eeg = s.eeg;
    h.has_robot = s.has_robot;
    h.has_camera = s.located.has_value() || !s.camera.reason.empty();
    h.eeg_rate = s.eeg_rate;
    h.eeg_quality = s.eeg_quality;
    emit r_.deviceHealth(h);
    if (!s.has_robot) return;
    if (!s.servos.empty()) emit r_.servoStates(s.servos, s.counters, s.stop_engaged);
    if (s.joints) emit r_.joints(*s.joints);
    if (!s.located) return;
    CameraSnapshot c;
    c.located = *s.located;
    c.raw = toQImage(s.frame);
    c.top = toQImage(c.located.top_view);
    c.located.top_view.release();
    c.fps = s.camera_fps;
    emit r_.cameraSnapshot(c);
  }
  std::atomic<int> asked_{0};

 private:
  SessionRunner& r_;
};

SessionRunner::SessionRunner(QObject* parent) : QObject(parent) {
  qRegisterMetaType<RunStarted>();
  qRegisterMetaType<protocol::SessionEvent>();
  qRegisterMetaType<std::shared_ptr<const eeg::EegChunk>>();
  qRegisterMetaType<protocol::TrialDecision>();
  qRegisterMetaType<protocol::ActionReport>();
  qRegisterMetaType<robot::ArmCommand>();
  qRegisterMetaType<std::vector<robot::ServoState>>();
  qRegisterMetaType<robot::BusCounters>();
  qRegisterMetaType<CameraSnapshot>();
  qRegisterMetaType<DeviceHealthSnapshot>();
  qRegisterMetaType<kinematics::ArmAngles>();
  qRegisterMetaType<std::shared_ptr<const study::RunOutcome>>();
}

SessionRunner::~SessionRunner() {
  abort();
  if (worker_.joinable()) worker_.join();
}

bool SessionRunner::start(const RunRequest& r, QString* error) {
  if (running_.load()) {
    if (error) *error = tr("a run is already going");
    return false;
  }
  if (const auto job = jobs_->current()) {
    if (error) *error = tr("a %1 is going: wait until it has ended").arg(QString::fromUtf8(study::jobKindName(job->kind())));
    return false;
  }
  if (worker_.joinable()) worker_.join();
  request_ = r;
  study::RunConfig c;
  c.protocol_file = r.protocol_file.toStdString();
  c.rig_file = r.rig_file.toStdString();
  c.model_file = r.model_file.toStdString();
  c.freeze_adaptation = r.freeze_adaptation;
  c.root = r.root.toStdString();
  c.participant = r.participant.toStdString();
  c.session = r.session;
  c.run = r.run;
  c.seed = r.seed;
  c.speed = r.rate <= 0 ? study::Speed::kMax : study::Speed::kRealTime;
  c.rate = r.rate <= 0 ? 1.0 : r.rate;
  c.expect_displayed = r.rate > 0;  // frames are only meaningful on a wall clock
  c.answers_intents = true;
  // About five device snapshots per wall second (one per session second in simulated time).
  c.monitor.period_s = r.rate <= 0 ? 1.0 : 0.2 * r.rate;
  c.monitor.camera = true;
  bridge_ = std::make_unique<Bridge>(*this);
  {
    std::lock_guard lock(mutex_);
    abort_requested_ = false;
  }
  running_ = true;
  worker_ = std::thread([this, c] { work(c); });
  return true;
}

void SessionRunner::work(study::RunConfig c) {
  QString error;
  std::shared_ptr<study::RunOutcome> outcome;
  try {
    auto opened = study::Run::open(c);
    if (!opened) {
      error = QString::fromStdString(opened.error().message);
    } else {
      std::shared_ptr<study::Run> run = std::move(*opened);
      run->addObserver(bridge_.get());
      const study::RunInfo& ri = run->info();
      RunStarted info;
      info.protocol = QString::fromStdString(ri.protocol);
      info.bci = ri.bci;
      info.trials = ri.trials;
      info.planned_s = ri.planned_s;
      info.rate = request_.rate;
      info.eeg = ri.eeg;
      info.has_robot = ri.has_robot;
      if (ri.model) info.model = std::make_shared<const kinematics::ArmModel>(*ri.model);  // training runs: none
      info.target_mm = ri.target_mm;
      info.home_mm = ri.home_mm;
      info.participant_view = ri.participant_view;
      info.camera_sees_robot = ri.camera_sees_robot;
      info.photodiode_patch = ri.photodiode_patch;
      info.participant_coordinates = ri.participant_coordinates;
      bool aborted_early = false;
      {
        std::lock_guard lock(mutex_);
        run_ = run;
        aborted_early = abort_requested_;
      }
      if (!jobs_->take(run)) aborted_early = true;  // another job came first: not run
      emit started(info);
      if (aborted_early) run->abort();
      auto r = run->start();
      if (r)
        outcome = std::make_shared<study::RunOutcome>(std::move(*r));
      else
        error = QString::fromStdString(r.error().message);
    }
  } catch (const LoadError& e) {
    error = QString::fromStdString(e.what());
  } catch (const std::exception& e) {
    error = QString::fromStdString(e.what());
  }
  std::shared_ptr<study::Run> last;
  {
    std::lock_guard lock(mutex_);
    last = std::move(run_);  // destroyed here, on the worker, not under the lock of a control
  }
  jobs_->release(last.get());
  last.reset();
  running_ = false;
  if (outcome)
    emit finished(outcome);
  else
    emit failed(error);
}

namespace {
std::shared_ptr<study::Run> current(std::mutex& m, const std::shared_ptr<study::Run>& run) {
  std::lock_guard lock(m);
  return run;
}
}  // namespace

std::shared_ptr<study::Run> SessionRunner::runForTesting() const { return current(mutex_, run_); }

void SessionRunner::pause() {
  if (auto run = current(mutex_, run_)) run->pause();
}

void SessionRunner::resume() {
  if (auto run = current(mutex_, run_)) (void)run->resume();  // refused while the stop is engaged
}

void SessionRunner::abort() {
  std::shared_ptr<study::Run> run;
  {
    std::lock_guard lock(mutex_);
    abort_requested_ = true;
    run = run_;
  }
  if (run) run->abort();
}

void SessionRunner::emergencyStop() {
  if (auto run = current(mutex_, run_)) {
    run->emergencyStop();
    log::warn("console", "EMERGENCY STOP: arm held, session paused");
  }
}

void SessionRunner::releaseStop() {
  if (auto run = current(mutex_, run_)) run->releaseStop();
}

bool SessionRunner::stopEngaged() const {
  auto run = current(mutex_, run_);
  return run && run->stopEngaged();
}

void SessionRunner::reportDisplayed(std::int64_t event_id) {
  if (auto run = current(mutex_, run_)) run->reportDisplayed(event_id);
}

double SessionRunner::sessionNow() const {
  auto run = current(mutex_, run_);
  return run ? run->sessionNow() : -1.0;
}

Progress SessionRunner::progress() const {
  Progress p;
  auto run = current(mutex_, run_);
  if (!run) return p;
  const study::Progress rp = run->progress();
  p.trial = rp.trial;
  p.trials = rp.trials;
  p.remaining_s = rp.remaining_s;
  p.total_s = rp.total_s;
  p.session_s = rp.session_s;
  p.phase = protocol::phaseName(rp.phase);
  return p;
}

void SessionRunner::answerIntent(const QString& cls) {
  auto run = current(mutex_, run_);
  if (!run || !bridge_) return;
  run->answerIntent(bridge_->asked_.load(), parseMiClass(cls.toStdString()));  // other text: not known
}

}  // namespace sabci::ui
