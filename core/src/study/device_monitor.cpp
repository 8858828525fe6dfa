#include "sabci/study/device_monitor.hpp"

#include <algorithm>

#include "sabci/common/log.hpp"

namespace sabci::study {

DeviceMonitor::DeviceMonitor(station::Station& station, time::Clock& clock, vision::Sight* sight, MonitorSettings s)
    : station_(station), clock_(clock), sight_(sight), settings_(s) {
  const eeg::StreamInfo& info = station.eeg().info();
  channels_ = info.channelCount();
  window_ = static_cast<std::size_t>(std::max(1.0, info.sampling_rate_hz));
  if (settings_.period_s > 0) last_.assign(channels_ * window_, 0.0f);
}

void DeviceMonitor::onEeg(const eeg::EegChunk& chunk) {
  received_ += static_cast<std::int64_t>(chunk.samples());
  if (last_.empty() || chunk.channels != channels_) return;
  for (std::size_t i = 0; i < chunk.samples(); ++i) {
    std::copy_n(chunk.data.begin() + static_cast<std::ptrdiff_t>(i * channels_), channels_,
                last_.begin() + static_cast<std::ptrdiff_t>(head_ * channels_));
    head_ = (head_ + 1) % window_;
    filled_ = std::min(filled_ + 1, window_);
  }
}

void DeviceMonitor::measureEeg(DeviceSnapshot& s) {
  const double nominal = station_.eeg().info().sampling_rate_hz;
  if (last_poll_s_ >= 0 && s.session_s > last_poll_s_)
    s.eeg_rate = static_cast<double>(received_ - received_at_poll_) / (s.session_s - last_poll_s_);
  else
    s.eeg_rate = nominal;  // the first poll: nothing to compare yet
  received_at_poll_ = received_;
  last_poll_s_ = s.session_s;
  if (filled_ == window_) {
    ordered_.resize(last_.size());
    const auto split = static_cast<std::ptrdiff_t>(head_ * channels_);  // the oldest sample
    std::copy(last_.begin() + split, last_.end(), ordered_.begin());
    std::copy(last_.begin(), last_.begin() + split, ordered_.begin() + (last_.end() - (last_.begin() + split)));
    // the montage's go/no-go (eeg::checkChannels: EOG judged as EOG, RMS against the montage, railing)
    const auto check = eeg::checkChannels(station_.eeg().info().labels, ordered_.data(), window_, nominal, settings_.mains_hz);
    s.eeg_quality = check.channels;
    s.eeg_go = check.go;
    s.eeg_summary = check.summary;
  }
  s.eeg = eegVerdict(s.eeg_rate, nominal, s.eeg_quality, settings_.rules);
  // the reason the experimenter reads: which channel, and why
  if (s.eeg.health == Health::kWarning && !s.eeg_summary.empty() && s.eeg_summary != "go" &&
      s.eeg.reason.find("samples/s") == std::string::npos)
    s.eeg.reason = s.eeg_summary;
}

DeviceMonitor::~DeviceMonitor() { stop(); }

void DeviceMonitor::start(std::function<void(const DeviceSnapshot&)> publish) {
  publish_ = std::move(publish);
  running_ = true;
  if (settings_.reads_off_thread && !reader_.joinable()) reader_ = std::thread([this] { readerLoop(); });
  if (station_.hasRobot() && settings_.arm_period_s > 0)
    fresh_next_ = clock_.scheduleIn(time::fromSeconds(settings_.arm_period_s), [this] { keepArmFresh(); });
  if (settings_.period_s > 0) next_ = clock_.scheduleIn(time::fromSeconds(settings_.period_s), [this] { poll(); });
}

void DeviceMonitor::stop() {
  running_ = false;
  clock_.cancel(next_);
  clock_.cancel(fresh_next_);
  if (!reader_.joinable()) return;
  {
    std::lock_guard lock(reader_mutex_);
    quit_ = true;
  }
  reader_wake_.notify_all();
  reader_.join();
}

void DeviceMonitor::toReader(std::function<void()> work) {
  try {
    work();
  } catch (const std::exception& e) {  // nothing crosses the thread
    log::error("monitor", "device read: ", e.what());
  } catch (...) {
    log::error("monitor", "device read: unknown error");
  }
}

void DeviceMonitor::readerLoop() {
  std::unique_lock lock(reader_mutex_);
  for (;;) {
    reader_wake_.wait(lock, [this] { return quit_ || poll_waiting_ || fresh_waiting_ || !logs_waiting_.empty(); });
    std::function<void()> work;
    if (!logs_waiting_.empty()) {  // the robot log's reads first, and all of them before quitting
      work = std::move(logs_waiting_.front());
      logs_waiting_.pop_front();
    } else if (quit_) {
      return;
    } else if (fresh_waiting_) {
      fresh_waiting_ = false;
      work = [this] { (void)station_.arm().refreshPositions(); };
    } else {
      work = [this, s = std::move(*poll_waiting_)]() mutable { readDevices(s); };
      poll_waiting_.reset();
    }
    reader_busy_ = true;
    lock.unlock();
    toReader(work);
    lock.lock();
    reader_busy_ = false;
  }
}

void DeviceMonitor::afterAction(std::function<void(const ServoStates&)> then) {
  auto work = [this, then = std::move(then)] {
    const ServoStates state = station_.hasRobot() ? station_.arm().readState() : ServoStates(std::vector<robot::ServoState>{});
    then(state);
  };
  if (reader_.joinable()) {
    std::unique_lock lock(reader_mutex_);
    if (!quit_ && logs_waiting_.size() < 64) {
      logs_waiting_.push_back(std::move(work));
      lock.unlock();
      reader_wake_.notify_all();
      return;
    }
  }
  toReader(work);
}

void DeviceMonitor::keepArmFresh() {
  if (!running_) return;
  const time::Nanos period = time::fromSeconds(settings_.arm_period_s);
  // A task's polls (every 20 ms) keep it fresh already; between tasks, the monitor reads. A read
  // that fails leaves the state stale: the next move then reads (and fails safe) itself.
  robot::Arm& arm = station_.arm();
  if (arm.stateAge() >= period) {
    if (reader_.joinable()) {
      {
        std::lock_guard lock(reader_mutex_);
        fresh_waiting_ = true;
      }
      reader_wake_.notify_all();
    } else {
      (void)arm.refreshPositions();
    }
  }
  fresh_next_ = clock_.scheduleIn(period, [this] { keepArmFresh(); });
}

void DeviceMonitor::poll() {
  if (!running_) return;
  DeviceSnapshot s;
  s.session_s = clock_.nowSeconds();  // the run's clock is on session time
  s.has_robot = station_.hasRobot();
  measureEeg(s);  // the EEG arrives on this thread
  next_ = clock_.scheduleIn(time::fromSeconds(settings_.period_s), [this] { poll(); });
  if (!reader_.joinable()) return readDevices(s);
  {
    std::lock_guard lock(reader_mutex_);
    if (reader_busy_ || poll_waiting_) {
      ++skipped_;  // the reader is still on the last one: this poll's reads are not queued
      return;
    }
    poll_waiting_ = std::move(s);
  }
  reader_wake_.notify_all();
}

void DeviceMonitor::readDevices(DeviceSnapshot& s) {
  if (s.has_robot) {
    robot::Arm& arm = station_.arm();
    if (auto states = arm.readState())
      s.servos = std::move(*states);
    else
      s.servo_error = states.error().message;
    s.counters = arm.bus().counters();
    s.stop_engaged = arm.stopEngaged();
    if (auto q = arm.readJoints()) s.joints = *q;
    s.robot = servoVerdict(s.servos, s.servo_error, s.stop_engaged, settings_.rules);
    if (settings_.camera && sight_) {
      auto look = sight_->look(true);
      if (!look) {
        s.camera = cameraVerdict(false, false, {}, look.error().message);
      } else {
        s.located = std::move(look->located);
        s.camera = cameraVerdict(s.located->ok, s.located->stale, s.located->error);
        s.frame = look->frame.bgr;
        grabs_s_.push_back(s.session_s);
        while (grabs_s_.size() > 1 && s.session_s - grabs_s_.front() > 2.0) grabs_s_.erase(grabs_s_.begin());
        if (grabs_s_.size() > 1)
          s.camera_fps = static_cast<double>(grabs_s_.size() - 1) / (grabs_s_.back() - grabs_s_.front());
      }
    }
  }
  if (publish_) publish_(s);
}

}  // namespace sabci::study
