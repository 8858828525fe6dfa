#include "sabci/study/device_health.hpp"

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

Health servoHealth(const std::vector<robot::ServoState>& servos, bool read_failed, bool stop_engaged,
                   const HealthRules& rules) {
  const ServoSummary s = summarise(servos);
  if (stop_engaged || read_failed || s.with_errors > 0) return Health::kError;
  return s.max_temperature_c > rules.servo_warning_c ? Health::kWarning : Health::kOk;
}

Health eegHealth(double samples_per_s, double nominal_hz, const std::vector<eeg::ChannelQuality>& channels,
                 const HealthRules& rules) {
  if (samples_per_s <= 0) return Health::kError;
  if (nominal_hz > 0 && samples_per_s < rules.eeg_rate_warning * nominal_hz) return Health::kWarning;
  for (const auto& c : channels)
    if (c.quality != eeg::Quality::kGood) return Health::kWarning;
  return Health::kOk;
}

Health cameraHealth(bool located, bool stale) { return located && !stale ? Health::kOk : Health::kWarning; }

Health displayHealth(int dropped_frames) { return dropped_frames > 0 ? Health::kWarning : Health::kOk; }

}  // namespace sabci::study
