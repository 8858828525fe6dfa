#include "sabci/study/geometry_check.hpp"

#include "sabci/common/log.hpp"
#include "sabci/kinematics/cga_ik.hpp"

namespace sabci::study {

namespace {
// After a stop: where the arm was held, read back, for the log. The reply also says the servos
// have taken the hold (a broadcast has none) before the bus closes.
void logHeld(robot::Arm& arm) {
  auto q = arm.readJoints();
  if (q)
    log::warn("robot", "geometry check stopped: arm held at J0 ", (*q)[0] * 57.29578, "°, J2 ", (*q)[1] * 57.29578,
              "°, J3 ", (*q)[2] * 57.29578, "°");
  else
    log::warn("robot", "geometry check stopped: arm held (", q.error().message, ")");
}
}  // namespace

GeometryCheck::GeometryCheck(const GeometryCheckConfig& c) : config_(c) {}

GeometryCheck::~GeometryCheck() = default;

Result<std::unique_ptr<GeometryCheck>> GeometryCheck::open(const GeometryCheckConfig& c) {
  if (!(c.speed_dps >= 0)) return makeError(ErrorCode::kBadInput, "the joint speed must not be negative");
  std::unique_ptr<GeometryCheck> job(new GeometryCheck(c));
  job->model_ = std::make_unique<kinematics::ArmModel>(kinematics::ArmModel::fromUrdfFile(c.rig.urdf));
  const kinematics::CgaIk ik(*job->model_);
  auto plan = robot::planGeometry(ik, robot::geometryPoses(ik, c.clearance_mm));
  if (!plan) return plan.error();
  job->plan_ = std::move(*plan);
  if (c.clock) {
    job->clock_ = c.clock;
  } else {
    job->own_clock_ = std::make_unique<time::SystemClock>();
    job->clock_ = job->own_clock_.get();
  }
  job->step_ = "ready";
  return job;
}

void GeometryCheck::addObserver(GeometryObserver* o) {
  if (!started_ && o) observers_.push_back(o);
}

Result<std::vector<robot::GeometryReading>> GeometryCheck::start() {
  if (started_) return makeError(ErrorCode::kRefused, "the check has already been started");
  started_ = true;
  {
    std::lock_guard lock(mutex_);
    if (stop_) return makeError(ErrorCode::kAborted, "stopped before the arm was opened");
    step_ = "opening the servo bus";
  }
  station::StationOptions o;
  o.need_robot = true;
  o.need_eeg = false;
  o.need_camera = false;
  o.reply_timeout = config_.reply_timeout;
  auto opened = station::Station::open(config_.rig, *clock_, o);
  if (!opened) {
    std::lock_guard lock(mutex_);
    step_ = "not opened";
    return opened.error();
  }
  std::unique_ptr<station::Station> station = std::move(*opened);
  robot::Arm& arm = station->arm();
  for (auto* ob : observers_) ob->onOpened(*station);
  struct Closing {
    GeometryCheck& job;
    station::Station& station;
    ~Closing() {
      for (auto* ob : job.observers_) ob->onClosing(station);
    }
  } closing{*this, *station};
  {
    std::lock_guard lock(mutex_);
    if (stop_) {  // a stop while the bus was being opened: hold, move nothing
      arm.emergencyStop();
      logHeld(arm);
      step_ = "held (emergency stop)";
      return makeError(ErrorCode::kAborted, "emergency stop: the arm is held where it is");
    }
    arm_ = &arm;
    step_ = "moving home";
  }
  log::info("robot", "geometry check on ", station->bus().describe(), ": ", plan_.poses.size(), " poses");
  auto r = robot::checkGeometry(arm, plan_, config_.speed_dps,
                                [this](const robot::GeometryReading& g, std::size_t i) { return atPose(g, i); });
  std::unique_lock lock(mutex_);
  arm_ = nullptr;  // the station closes when this returns: a stop from now on has no arm to hold
  if (stop_) {  // held, during the check or just after it: read back (the servos took the hold)
    lock.unlock();
    logHeld(arm);
    lock.lock();
  }
  if (!r) {
    step_ = stop_ ? "held (emergency stop)" : "held: " + r.error().message;
    if (stop_) return makeError(ErrorCode::kAborted, "emergency stop: the arm is held where it is");
    return r.error();
  }
  step_ = "done: the arm is home";
  return r;
}

Status GeometryCheck::atPose(const robot::GeometryReading& g, std::size_t index) {
  {
    std::lock_guard lock(mutex_);
    done_ = static_cast<int>(index) + 1;
    step_ = "at " + g.pose.name + (config_.step ? ": measure the tool point, then go on" : "");
  }
  for (auto* ob : observers_) ob->onPose(g, index, plan_.poses.size());
  std::unique_lock lock(mutex_);
  if (config_.step) {
    waiting_ = true;
    wake_.wait(lock, [this] { return go_on_ || stop_; });
    waiting_ = false;
    go_on_ = false;
  }
  if (stop_) return makeError(ErrorCode::kAborted, "emergency stop");
  step_ = index + 1 < plan_.poses.size() ? "moving to " + plan_.poses[index + 1].name : "returning home";
  return {};
}

void GeometryCheck::next() {
  std::lock_guard lock(mutex_);
  go_on_ = true;
  wake_.notify_all();
}

bool GeometryCheck::waitingAtPose() const {
  std::lock_guard lock(mutex_);
  return waiting_;
}

void GeometryCheck::emergencyStop() {
  // Under the job's lock: the station cannot close while its arm is being held. The hold is made
  // here, on the calling thread (robot::Arm::emergencyStop), never left to the job's thread.
  std::lock_guard lock(mutex_);
  stop_ = true;
  if (arm_) arm_->emergencyStop();
  wake_.notify_all();
}

void GeometryCheck::releaseStop() {
  std::lock_guard lock(mutex_);
  if (arm_) arm_->releaseStop();
}

bool GeometryCheck::stopEngaged() const {
  std::lock_guard lock(mutex_);
  return arm_ ? arm_->stopEngaged() : stop_;
}

JobProgress GeometryCheck::jobProgress() const {
  std::lock_guard lock(mutex_);
  JobProgress p;
  p.done = done_;
  p.total = static_cast<int>(plan_.poses.size());
  p.step = step_;
  p.stop_engaged = arm_ ? arm_->stopEngaged() : stop_;
  return p;
}

}  // namespace sabci::study
