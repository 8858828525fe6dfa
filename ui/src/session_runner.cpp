#include "sabci/ui/session_runner.hpp"

#include <QDir>
#include <QTimer>
#include <chrono>
#include <opencv2/imgproc.hpp>

#include "sabci/common/load_error.hpp"
#include "sabci/common/log.hpp"
#include "sabci/protocol/protocol.hpp"

namespace sabci::ui {

namespace {

double wallNow() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

QImage toQImage(const cv::Mat& bgr) {
  if (bgr.empty()) return {};
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return QImage(rgb.data, rgb.cols, rgb.rows, static_cast<qsizetype>(rgb.step), QImage::Format_RGB888).copy();
}

}  // namespace

// The session's observer: every callback (engine thread) becomes a queued signal.
class SessionRunner::Bridge final : public protocol::SessionObserver {
 public:
  explicit Bridge(SessionRunner& r) : r_(r) {}
  void onEvent(const protocol::SessionEvent& e) override { emit r_.sessionEvent(e); }
  void onEeg(const eeg::EegChunk& c) override { emit r_.eegChunk(std::make_shared<const eeg::EegChunk>(c)); }
  void onDecision(const protocol::TrialDecision& d) override { emit r_.decision(d); }
  void onAction(const protocol::ActionReport& a) override { emit r_.action(a); }

 private:
  SessionRunner& r_;
};

SessionRunner::SessionRunner(QObject* parent) : QObject(parent), poll_timer_(new QTimer(this)) {
  qRegisterMetaType<RunStarted>();
  qRegisterMetaType<protocol::SessionEvent>();
  qRegisterMetaType<std::shared_ptr<const eeg::EegChunk>>();
  qRegisterMetaType<protocol::TrialDecision>();
  qRegisterMetaType<protocol::ActionReport>();
  qRegisterMetaType<robot::ArmCommand>();
  qRegisterMetaType<std::vector<robot::ServoState>>();
  qRegisterMetaType<robot::BusCounters>();
  qRegisterMetaType<CameraSnapshot>();
  qRegisterMetaType<kinematics::ArmAngles>();
  qRegisterMetaType<std::shared_ptr<const study::RunOutcome>>();
  poll_timer_->setInterval(200);  // 5 device polls per wall second
  connect(poll_timer_, &QTimer::timeout, this, [this] { schedulePoll(); });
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
  if (worker_.joinable()) worker_.join();
  request_ = r;
  study::RunConfig c;
  c.protocol_file = r.protocol_file.toStdString();
  c.rig_file = r.rig_file.toStdString();
  c.model_file = r.model_file.toStdString();
  c.root = r.root.toStdString();
  c.participant = r.participant.toStdString();
  c.session = r.session;
  c.run = r.run;
  c.seed = r.seed;
  c.speed = r.rate <= 0 ? study::Speed::kMax : study::Speed::kRealTime;
  c.rate = r.rate <= 0 ? 1.0 : r.rate;
  c.expect_displayed = r.rate > 0;  // frames are only meaningful on a wall clock
  bridge_ = std::make_unique<Bridge>(*this);
  c.observers = {bridge_.get()};
  c.intents = this;
  {
    std::lock_guard lock(intent_mutex_);
    intent_cancelled_ = false;
    intent_waiting_ = false;
  }
  locator_.reset();
  grab_times_.clear();
  running_ = true;
  poll_timer_->start();
  worker_ = std::thread([this, c] { work(c); });
  return true;
}

void SessionRunner::work(study::RunConfig c) {
  c.on_ready = [this](protocol::SessionEngine& engine, station::Station& st) {
    {
      std::lock_guard lock(mutex_);
      engine_ = &engine;
      station_ = &st;
    }
    locator_ = std::make_unique<vision::TrackedLocator>(st.visionSettings());
    RunStarted info;
    info.trials = engine.trialCount();
    info.planned_s = engine.plannedTotalS();
    info.rate = request_.rate;
    info.eeg = st.eeg().info();
    info.has_robot = st.hasRobot();
    if (st.hasRobot()) info.model = std::make_shared<const kinematics::ArmModel>(st.model());  // training runs: none
    const protocol::Protocol& p = engine.protocol();
    info.protocol = QString::fromStdString(p.name);
    info.bci = study::bciName(p.bci);
    info.target_mm = p.target_mm;
    if (p.home_mm) info.home_mm = *p.home_mm;
    if (st.hasRobot()) st.arm().addCommandListener([this](const robot::ArmCommand& cmd) { emit armCommand(cmd); });
    emit started(info);
  };
  c.on_done = [this] {
    std::lock_guard lock(mutex_);
    engine_ = nullptr;
    station_ = nullptr;
  };
  QString error;
  std::shared_ptr<study::RunOutcome> outcome;
  try {
    auto r = study::runProtocol(c);
    if (r)
      outcome = std::make_shared<study::RunOutcome>(std::move(*r));
    else
      error = QString::fromStdString(r.error().message);
  } catch (const LoadError& e) {
    error = QString::fromStdString(e.what());
  } catch (const std::exception& e) {
    error = QString::fromStdString(e.what());
  }
  {
    std::lock_guard lock(mutex_);
    engine_ = nullptr;
    station_ = nullptr;
  }
  running_ = false;
  QMetaObject::invokeMethod(poll_timer_, &QTimer::stop, Qt::QueuedConnection);
  if (outcome)
    emit finished(outcome);
  else
    emit failed(error);
}

void SessionRunner::pause() {
  std::lock_guard lock(mutex_);
  if (engine_) engine_->pause();
}

void SessionRunner::resume() {
  std::lock_guard lock(mutex_);
  if (!engine_) return;
  if (station_ && station_->hasRobot() && station_->arm().stopEngaged()) return;  // release the stop first
  engine_->resume();
}

void SessionRunner::abort() {
  {
    std::lock_guard lock(intent_mutex_);
    intent_cancelled_ = true;
  }
  intent_cv_.notify_all();
  std::lock_guard lock(mutex_);
  if (engine_) engine_->abort();
}

void SessionRunner::emergencyStop() {
  std::lock_guard lock(mutex_);
  if (!engine_) return;
  if (station_->hasRobot()) {
    robot::Arm& arm = station_->arm();
    arm.requestStop();  // at once: every later command refused, a move's wait ends
    // then hold every servo where it is, on the engine's thread
    engine_->clock().schedule(engine_->clock().now(), [&arm] { arm.emergencyStop(); });
  }
  engine_->pause();
  log::warn("console", "EMERGENCY STOP: arm halted, session paused");
  emit stopChanged(true);
}

void SessionRunner::releaseStop() {
  std::lock_guard lock(mutex_);
  if (!engine_ || !station_->hasRobot()) return;
  station_->arm().releaseStop();
  log::info("console", "emergency stop released");
  emit stopChanged(false);
}

bool SessionRunner::stopEngaged() const {
  std::lock_guard lock(mutex_);
  return engine_ && station_->hasRobot() && station_->arm().stopEngaged();
}

void SessionRunner::reportDisplayed(std::int64_t event_id) {
  std::lock_guard lock(mutex_);
  if (!engine_) return;
  engine_->reportDisplayed(event_id, engine_->clock().nowSeconds() - engine_->startClockS());
}

double SessionRunner::sessionNow() const {
  std::lock_guard lock(mutex_);
  return engine_ ? engine_->clock().nowSeconds() - engine_->startClockS() : -1.0;
}

Progress SessionRunner::progress() const {
  std::lock_guard lock(mutex_);
  Progress p;
  if (!engine_) return p;
  p.trial = engine_->currentTrial();
  p.trials = engine_->trialCount();
  p.remaining_s = engine_->plannedRemainingS();
  p.total_s = engine_->plannedTotalS();
  p.session_s = engine_->clock().nowSeconds() - engine_->startClockS();
  p.phase = protocol::phaseName(engine_->phase());
  return p;
}

void SessionRunner::answerIntent(const QString& cls) {
  {
    std::lock_guard lock(intent_mutex_);
    if (!intent_waiting_) return;
    intent_answer_ = cls.toStdString();
    intent_waiting_ = false;
  }
  intent_cv_.notify_all();
}

std::string SessionRunner::intent(int trial) {
  std::unique_lock lock(intent_mutex_);
  if (intent_cancelled_) return "NONE";
  intent_waiting_ = true;
  intent_answer_.clear();
  emit intentRequested(trial);
  intent_cv_.wait(lock, [this] { return !intent_waiting_ || intent_cancelled_; });
  intent_waiting_ = false;
  return intent_answer_.empty() ? "NONE" : intent_answer_;
}

void SessionRunner::schedulePoll() {
  std::lock_guard lock(mutex_);
  if (!engine_ || poll_pending_.exchange(true)) return;
  engine_->clock().schedule(engine_->clock().now(), [this] { poll(); });
}

void SessionRunner::poll() {
  poll_pending_ = false;
  station::Station* st = nullptr;
  {
    std::lock_guard lock(mutex_);
    st = station_;
  }
  if (!st || !st->hasRobot()) return;
  robot::Arm& arm = st->arm();
  if (auto states = arm.readState()) emit servoStates(*states, st->bus().counters(), arm.stopEngaged());
  if (auto q = arm.readJoints()) emit joints(*q);
  if (!locator_) return;
  auto frame = st->camera().grab();
  if (!frame) return;
  CameraSnapshot s;
  s.located = locator_->update(frame->bgr, true);
  s.raw = toQImage(frame->bgr);
  s.top = toQImage(s.located.top_view);
  s.located.top_view.release();
  const double now = wallNow();
  grab_times_.push_back(now);
  while (grab_times_.size() > 1 && now - grab_times_.front() > 2.0) grab_times_.erase(grab_times_.begin());
  if (grab_times_.size() > 1) s.fps = (grab_times_.size() - 1) / (grab_times_.back() - grab_times_.front());
  emit cameraSnapshot(s);
}

}  // namespace sabci::ui
