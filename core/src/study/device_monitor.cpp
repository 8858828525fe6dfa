#include "sabci/study/device_monitor.hpp"

namespace sabci::study {

DeviceMonitor::DeviceMonitor(station::Station& station, time::Clock& clock, vision::TrackedLocator* locator,
                             MonitorSettings s)
    : station_(station), clock_(clock), locator_(locator), settings_(s) {}

void DeviceMonitor::start(double clock_zero_s, std::function<void(const DeviceSnapshot&)> publish) {
  if (settings_.period_s <= 0) return;
  zero_s_ = clock_zero_s;
  publish_ = std::move(publish);
  running_ = true;
  next_ = clock_.scheduleIn(time::fromSeconds(settings_.period_s), [this] { poll(); });
}

void DeviceMonitor::stop() {
  running_ = false;
  clock_.cancel(next_);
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
  if (s.has_robot) {
    robot::Arm& arm = station_.arm();
    if (auto states = arm.readState())
      s.servos = std::move(*states);
    else
      s.servo_error = states.error().message;
    s.counters = arm.bus().counters();
    s.stop_engaged = arm.stopEngaged();
    if (auto q = arm.readJoints()) s.joints = *q;
    if (settings_.camera && locator_) {
      if (auto frame = station_.camera().grab()) {
        s.located = locator_->update(frame->bgr, true);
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
