#pragma once
// The run's device monitor (docs/architecture.md, "Time and threads"): the only reader of devices
// besides the controllers: servo states and joint angles read back, the bus counters and the
// stop latch, (when asked) a camera frame located by the run's one locator (vision::Sight), and
// the EEG's rate and per-channel quality over its last second. The health rules
// (study/device_health) are applied to every snapshot, which goes to the run's observers (the
// console draws from them; nothing above core reads a device).
//
// Its polls are events on the run's clock. In a real-time run (MonitorSettings::reads_off_thread)
// a poll only takes the EEG's figures there and hands the device reads (which can block: up to
// 3 x 20 ms a read on a dead bus) to the monitor's own reader thread, so they never delay the
// timeline; the bus and the Sight serialise them with the controller's. A poll due while the
// reader is still busy is skipped (counted), never queued. At --speed max (a VirtualClock, whose
// time does not move during a read) everything runs as the event, deterministically.
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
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
#include "sabci/vision/sight.hpp"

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
  bool eeg_go = true;        // the montage's go/no-go (eeg::checkChannels), once a window is in
  std::string eeg_summary;  // "go", or "no go: C3 flat; fair: T4 RMS 4.5x the montage's"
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
  // The servo and camera reads on the monitor's own thread (real-time runs: study::Run sets it
  // for a wall clock), not as the clock's events.
  bool reads_off_thread = false;
  HealthRules rules;
  double mains_hz = 60.0;  // for the EEG's line-noise measure
};

class DeviceMonitor {
 public:
  using ServoStates = Result<std::vector<robot::ServoState>>;
  DeviceMonitor(station::Station& station, time::Clock& clock, vision::Sight* sight, MonitorSettings s);
  ~DeviceMonitor();  // stop()
  DeviceMonitor(const DeviceMonitor&) = delete;
  DeviceMonitor& operator=(const DeviceMonitor&) = delete;
  // The EEG the run read (on the clock's thread): kept for the last second's quality.
  void onEeg(const eeg::EegChunk& chunk);
  // From now (the session start) on, a poll every period; each snapshot to `publish`, on the
  // reader thread when reads are off the timeline's, else on the clock's.
  void start(std::function<void(const DeviceSnapshot&)> publish);
  // On the clock's thread: no poll after it; a read in flight ends first, and every servo read
  // asked for by afterAction is made and handed on (the robot log loses nothing).
  void stop();
  // The servos' state after an action, for the robot log: read (where the monitor reads), then
  // given to `then`. Asked on the clock's thread; at most 64 waiting (more: read at once here).
  void afterAction(std::function<void(const ServoStates&)> then);
  std::int64_t skippedPolls() const { return skipped_.load(); }

 private:
  void poll();
  void readDevices(DeviceSnapshot& s);  // servos, camera, their verdicts; then publish
  void readerLoop();
  void toReader(std::function<void()> work);
  station::Station& station_;
  time::Clock& clock_;
  vision::Sight* sight_;
  MonitorSettings settings_;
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
  // The reader (reads_off_thread): one poll and one freshness read at most waiting, the logs' reads in order.
  std::thread reader_;
  std::mutex reader_mutex_;
  std::condition_variable reader_wake_;
  std::optional<DeviceSnapshot> poll_waiting_;
  bool fresh_waiting_ = false, reader_busy_ = false, quit_ = false;
  std::deque<std::function<void()>> logs_waiting_;
  std::atomic<std::int64_t> skipped_{0};
};

}  // namespace sabci::study
