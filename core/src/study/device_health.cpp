#include "sabci/study/device_health.hpp"

#include "sabci/robot/protocol1.hpp"

#include <algorithm>
#include <cstdlib>

namespace sabci::study {

const char* healthName(Health h) {
  switch (h) {
    case Health::kOk:
      return "ok";
    case Health::kWarning:
      return "warning";
    case Health::kError:
      return "error";
  }
  return "?";
}

ServoSummary summarise(const std::vector<robot::ServoState>& servos) {
  ServoSummary s;
  s.servos = static_cast<int>(servos.size());
  for (const auto& x : servos) {
    s.max_temperature_c = std::max(s.max_temperature_c, x.temperature_c);
    s.max_load = std::max(s.max_load, std::abs(x.load));
    s.with_errors += x.error != 0;
    s.torque_on += x.torque;
  }
  return s;
}

Verdict servoVerdict(const std::vector<robot::ServoState>& servos, const std::string& read_error, bool stop_engaged,
                     const HealthRules& rules) {
  if (stop_engaged) return {Health::kError, "EMERGENCY STOP engaged: the arm is held"};
  if (!read_error.empty()) return {Health::kError, "servos not read: " + read_error};
  for (const auto& x : servos)
    if (x.error)
      return {Health::kError,
              "servo " + std::to_string(x.id) + " (" + x.joint + "): " + robot::protocol1::describeErrors(x.error)};
  for (const auto& x : servos)
    if (x.temperature_c > rules.servo_warning_c)
      return {Health::kWarning, "servo " + std::to_string(x.id) + " (" + x.joint + ") at " +
                                    std::to_string(x.temperature_c) + " °C (warning above " +
                                    std::to_string(rules.servo_warning_c) + " °C)"};
  return {};
}

Health servoHealth(const std::vector<robot::ServoState>& servos, bool read_failed, bool stop_engaged,
                   const HealthRules& rules) {
  return servoVerdict(servos, read_failed ? "read failed" : "", stop_engaged, rules).health;
}

Verdict eegVerdict(double samples_per_s, double nominal_hz, const std::vector<eeg::ChannelQuality>& channels,
                   const HealthRules& rules) {
  if (samples_per_s <= 0) return {Health::kError, "no samples"};
  if (nominal_hz > 0 && samples_per_s < rules.eeg_rate_warning * nominal_hz)
    return {Health::kWarning, std::to_string(static_cast<long>(samples_per_s + 0.5)) + " samples/s of " +
                                  std::to_string(static_cast<long>(nominal_hz + 0.5)) + " Hz"};
  int fair = 0, bad = 0;
  for (const auto& c : channels) {
    fair += c.quality == eeg::Quality::kFair;
    bad += c.quality == eeg::Quality::kBad;
  }
  if (fair + bad > 0)
    return {Health::kWarning, std::to_string(fair) + " channel(s) fair, " + std::to_string(bad) + " bad"};
  return {};
}

Health eegHealth(double samples_per_s, double nominal_hz, const std::vector<eeg::ChannelQuality>& channels,
                 const HealthRules& rules) {
  return eegVerdict(samples_per_s, nominal_hz, channels, rules).health;
}

Verdict cameraVerdict(bool located, bool stale, const std::string& locate_error, const std::string& grab_error) {
  if (!grab_error.empty()) return {Health::kError, "no frame: " + grab_error};
  if (!located) return {Health::kWarning, locate_error.empty() ? "the table is not located" : locate_error};
  if (stale)
    return {Health::kWarning, (locate_error.empty() ? std::string("markers not found") : locate_error) +
                                  ": the last frame's homography is used"};
  return {};
}

Health cameraHealth(bool located, bool stale) { return cameraVerdict(located, stale).health; }

Verdict displayVerdict(int dropped_frames) {
  if (dropped_frames > 0) return {Health::kWarning, std::to_string(dropped_frames) + " dropped frame(s): onsets may be late"};
  return {};
}

Health displayHealth(int dropped_frames) { return displayVerdict(dropped_frames).health; }

}  // namespace sabci::study
