#pragma once
// The health rules behind the experimenter's traffic lights, one place for all of them, named
// and tested headless (tests/study/device_health_test.cpp). The device monitor applies them to
// every snapshot; the console only draws the result.
#include <string>
#include <vector>

#include "sabci/eeg/signal_quality.hpp"
#include "sabci/robot/arm.hpp"

namespace sabci::study {

enum class Health { kOk, kWarning, kError };
const char* healthName(Health h);

// A rule's verdict and why, as the experimenter reads it next to the light (empty when ok).
struct Verdict {
  Health health = Health::kOk;
  std::string reason;
};

struct HealthRules {
  // A servo hotter than this is a warning, before the servo's own overheating shutdown (its
  // control table's Highest Limit Temperature) holds it.
  int servo_warning_c = 70;
  // EEG samples per second below this fraction of the nominal rate: a warning; none: an error.
  double eeg_rate_warning = 0.9;
};

struct ServoSummary {
  int servos = 0, torque_on = 0, with_errors = 0;
  int max_temperature_c = 0;
  int max_load = 0;  // 0.1 % of max torque
};
ServoSummary summarise(const std::vector<robot::ServoState>& servos);

// Error: the stop is engaged, the servos could not be read (`read_error` says why), or one reports
// an error; warning: too hot; else ok.
Verdict servoVerdict(const std::vector<robot::ServoState>& servos, const std::string& read_error, bool stop_engaged,
                     const HealthRules& rules = {});
Health servoHealth(const std::vector<robot::ServoState>& servos, bool read_failed, bool stop_engaged,
                   const HealthRules& rules = {});
// Error: no sample; warning: a rate below the rule, or a channel fair or bad; else ok.
Verdict eegVerdict(double samples_per_s, double nominal_hz, const std::vector<eeg::ChannelQuality>& channels,
                   const HealthRules& rules = {});
Health eegHealth(double samples_per_s, double nominal_hz, const std::vector<eeg::ChannelQuality>& channels,
                 const HealthRules& rules = {});
// Ok only when the frame was located afresh (all markers, a homography of this frame); a frame
// that could not be grabbed is an error (`grab_error`), one not located a warning (`locate_error`).
Verdict cameraVerdict(bool located, bool stale, const std::string& locate_error = {}, const std::string& grab_error = {});
Health cameraHealth(bool located, bool stale);
// Any dropped frame of the stimulus display is a warning (its onsets may be late).
Verdict displayVerdict(int dropped_frames);
Health displayHealth(int dropped_frames);

}  // namespace sabci::study
