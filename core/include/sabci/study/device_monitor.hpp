#pragma once
// The run's device monitor (docs/architecture.md, "Time and threads"): the only reader of devices
// besides the controllers. It runs as events on the run's clock, so it never races a controller
// on the bus or the camera: servo states and joint angles read back, the bus counters and the
// stop latch, (when asked) a camera frame located by the run's one locator, and the EEG's rate
// and per-channel quality over its last second. The health rules (study/device_health) are
// applied to every snapshot, which goes to the run's observers (the console draws from them;
// nothing above core reads a device).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sabci/eeg/eeg_source.hpp"
#include "sabci/eeg/signal_quality.hpp"
#include "sabci/kinematics/arm_model.hpp"
#include "sabci/robot/arm.hpp"
#include "sabci/station/station.hpp"
#include "sabci/study/device_health.hpp"
#include "sabci/time/clock.hpp"
#include "sabci/vision/locator.hpp"

namespace sabci::study {

struct DeviceSnapshot {
  double session_s = 0;
  bool has_robot = false;
  std::vector<robot::ServoState> servos;  // empty when the read failed (servo_error says why)
  std::string servo_error;
  robot::BusCounters counters;
  bool stop_engaged = false;
  std::optional<kinematics::ArmAngles> joints;  // read back
  cv::Mat frame;                                // BGR, empty without a camera poll
  std::optional<vision::LocateResult> located;  // with its top view
  double camera_fps = 0;                        // grabs per second of session time
  // EEG over the last second received: samples per second of session time, each channel's quality
  double eeg_rate = 0;
  std::vector<eeg::ChannelQuality> eeg_quality;
  // The health rules' verdicts (study/device_health) with their reasons: the console's lights.
  Verdict robot, camera, eeg;
};

struct MonitorSettings {
  double period_s = 0;  // snapshots; 0: none (a headless run has no one to show them to)
  // The arm's present positions, read this often between tasks whatever period_s is (a move
  // starts from them while they are fresh, robot::ArmSettings::state_fresh: a decision reaches
  // the wire without reading the servos first). 0: never.
  double arm_period_s = 0.05;
  bool camera = false;  // grab and locate a frame at every poll
  HealthRules rules;
  double mains_hz = 60.0;  // for the EEG's line-noise measure
};

class DeviceMonitor {
 public:
  DeviceMonitor(station::Station& station, time::Clock& clock, vision::TrackedLocator* locator, MonitorSettings s);
  // The EEG the run read (on the clock's thread): kept for the last second's quality.
  void onEeg(const eeg::EegChunk& chunk);
  // From `clock_zero_s` (the session start) on, a poll every period; each snapshot to `publish`.
  void start(double clock_zero_s, std::function<void(const DeviceSnapshot&)> publish);
  void stop();  // on the clock's thread
  // The servos' state now (after an action, for the robot log); on the clock's thread.
  Result<std::vector<robot::ServoState>> readServos();

 private:
  void poll();
  station::Station& station_;
  time::Clock& clock_;
  vision::TrackedLocator* locator_;
  MonitorSettings settings_;
  double zero_s_ = 0;
  std::function<void(const DeviceSnapshot&)> publish_;
  time::EventId next_ = 0, fresh_next_ = 0;
  void keepArmFresh();
  bool running_ = false;
  std::vector<double> grabs_s_;  // session seconds of recent grabs
  void measureEeg(DeviceSnapshot& s);
  std::size_t channels_ = 0, window_ = 0;  // samples in a second
  std::vector<float> last_;                // the last second, sample-major, a ring from head_
  std::size_t head_ = 0, filled_ = 0;
  std::int64_t received_ = 0, received_at_poll_ = 0;
  double last_poll_s_ = -1;
  std::vector<float> ordered_;  // scratch: the ring in time order
};

}  // namespace sabci::study
