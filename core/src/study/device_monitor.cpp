#include "sabci/study/device_monitor.hpp"

#include <algorithm>

namespace sabci::study {

DeviceMonitor::DeviceMonitor(station::Station& station, time::Clock& clock, vision::TrackedLocator* locator,
                             MonitorSettings s)
    : station_(station), clock_(clock), locator_(locator), settings_(s) {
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
    for (std::size_t c = 0; c < channels_; ++c)
      s.eeg_quality.push_back(eeg::channelQuality(ordered_.data() + c, window_, channels_, nominal, settings_.mains_hz));
  }
  s.eeg = eegVerdict(s.eeg_rate, nominal, s.eeg_quality, settings_.rules);
}

void DeviceMonitor::start(double clock_zero_s, std::function<void(const DeviceSnapshot&)> publish) {
  zero_s_ = clock_zero_s;
  publish_ = std::move(publish);
  running_ = true;
  if (station_.hasRobot() && settings_.arm_period_s > 0)
    fresh_next_ = clock_.scheduleIn(time::fromSeconds(settings_.arm_period_s), [this] { keepArmFresh(); });
  if (settings_.period_s > 0) next_ = clock_.scheduleIn(time::fromSeconds(settings_.period_s), [this] { poll(); });
}

void DeviceMonitor::stop() {
  running_ = false;
  clock_.cancel(next_);
  clock_.cancel(fresh_next_);
}

void DeviceMonitor::keepArmFresh() {
  if (!running_) return;
  const time::Nanos period = time::fromSeconds(settings_.arm_period_s);
  // A task's polls (every 20 ms) keep it fresh already; between tasks, the monitor reads. A read
  // that fails leaves the state stale: the next move then reads (and fails safe) itself.
  robot::Arm& arm = station_.arm();
  if (arm.stateAge() >= period) (void)arm.refreshPositions();
  fresh_next_ = clock_.scheduleIn(period, [this] { keepArmFresh(); });
}

Result<std::vector<robot::ServoState>> DeviceMonitor::readServos() {
  if (!station_.hasRobot()) return std::vector<robot::ServoState>{};
  return station_.arm().readState();
}

void DeviceMonitor::poll() {
  if (!running_) return;
  DeviceSnapshot s;
  s.session_s = clock_.nowSeconds() - zero_s_;
  s.has_robot = station_.hasRobot();
  measureEeg(s);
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
    if (settings_.camera && locator_) {
      auto frame = station_.camera().grab();
      if (!frame) {
        s.camera = cameraVerdict(false, false, {}, frame.error().message);
      } else {
        s.located = locator_->update(frame->bgr, true);
        s.camera = cameraVerdict(s.located->ok, s.located->stale, s.located->error);
        s.frame = frame->bgr;
        grabs_s_.push_back(s.session_s);
        while (grabs_s_.size() > 1 && s.session_s - grabs_s_.front() > 2.0) grabs_s_.erase(grabs_s_.begin());
        if (grabs_s_.size() > 1)
          s.camera_fps = static_cast<double>(grabs_s_.size() - 1) / (grabs_s_.back() - grabs_s_.front());
      }
    }
  }
  if (publish_) publish_(s);
  next_ = clock_.scheduleIn(time::fromSeconds(settings_.period_s), [this] { poll(); });
}

}  // namespace sabci::study
