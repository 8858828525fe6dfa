#pragma once
// Timing a lab can prove (docs/timing.md): onsets found on a recording's sensor channels (a
// photodiode on the participant screen's patch, the sound card's output into an AUX input),
// paired with the recorded events, and the lag of each: in the EEG's own time base, so what an
// analysis must shift its epochs by.
//
// Detection, per channel: y = polarity x (a level: the photodiode) or |x - median x| (a tone: the
// audio), its two levels from the channel itself (rest: the median of y; on: the median of the
// samples above half-way to the maximum), refused when they are not two (less than 20 noise SDs
// apart: no onset on the channel, a wrong channel or polarity). An onset is the crossing of
// rest + on_fraction (on - rest), interpolated between the two samples around it (linear), once
// the channel has been below rest + off_fraction (on - rest) for hold_s (hysteresis; a tone
// falls to zero twice a period and is not a new onset).
#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"

namespace sabci::analysis {

enum class SensorSignal : std::uint8_t { kLevel, kTone };

struct OnsetDetection {
  std::vector<double> onsets_s;  // from the recording's first sample
  double rest = 0, on = 0, noise_sd = 0;
};
struct DetectOptions {
  double on_fraction = 0.5, off_fraction = 0.25, hold_s = 0.03;
};
// `x`: one channel, `n` samples at `stride` floats apart.
Result<OnsetDetection> detectOnsets(const float* x, std::size_t n, std::size_t stride, double fs, int polarity,
                                    SensorSignal kind, const DetectOptions& o = {});

struct TimedEvent {
  double onset_s = 0;                                          // software onset
  double displayed_s = std::numeric_limits<double>::quiet_NaN();  // when its frame was shown (NaN: not known)
};

struct LagStats {
  int n = 0;
  double mean = 0, sd = 0, median = 0, p95 = 0, max = 0, min = 0;  // ms
};
LagStats lagStats(std::vector<double> lags_ms);

struct EventTiming {
  std::string event_type;  // "stimulus", "beep"
  std::string sensor;      // "photodiode", "audio"
  std::string channel;
  int events = 0, onsets = 0, missed = 0, extra = 0;
  bool from_displayed = false;  // lag is from displayed_onset (every paired event had one)
  LagStats lag;                 // from displayed_onset when known, else from the software onset
  LagStats onset_lag;           // from the software onset
  std::vector<double> lags_ms;  // of `lag`, per paired event in order
};
// Pairs each event with the first detected onset from 5 ms before its reference (displayed, else
// software onset) to max_lag_s after it, each onset used once; the rest are missed and extra.
EventTiming pairOnsets(const std::vector<TimedEvent>& events, const std::vector<double>& onsets_s,
                       double max_lag_s = 0.5);

// A recording measured: its sensors (given, or the run's rig copy in sourcedata), its events (the
// BIDS _events.tsv beside it with displayed_onset, else the recording's own: stimulus = a class
// label or "stimulus:*", beep = "beep"), per sensor the events it times (photodiode: stimulus;
// audio: beep).
struct SensorChannel {
  std::string channel;
  int polarity = 1;
};
struct TimingSensors {
  std::optional<SensorChannel> photodiode, audio;
  bool any() const { return photodiode || audio; }
};
// The loop to the arm, per decision that moved it, from a run's files: the epoch's end (the
// stimulus's onset + the model's window end and the margin after it) -> the decision event ->
// the first goal byte (the robot log's `move`, stamped when its bytes left) -> the arm's first
// movement (its `motion` row: the first read-back position off the start, stamped when read, so
// quantised by the arm's poll period, 20 ms). On a run at --speed max all are in virtual time.
struct LoopTiming {
  LagStats epoch_to_decision, decision_to_wire, wire_to_motion;
  int decisions = 0, moves = 0;
  bool defined() const { return decisions > 0; }
};
// From a run's events table, robot log and model copy (empty when it has none of them).
LoopTiming loopTiming(const std::vector<std::map<std::string, std::string>>& events,
                      const std::vector<std::map<std::string, std::string>>& robot, double window_end_s);

struct RecordingTiming {
  std::filesystem::path file;
  double fs = 0;
  std::string sensors_from;  // "the run's rig (FILE)" or "given"; empty: no sensor
  std::vector<EventTiming> events;
  LoopTiming loop;
};
Result<RecordingTiming> measureRecording(const std::filesystem::path& file, const TimingSensors& given = {});
nlohmann::json recordingTimingJson(const RecordingTiming& t);
// "Measured by sabci-cli timing: " and one clause per event type: "stimulus 70.1 ms (SD 2.0, p95 72.7, n 30 of 30, missed 0, extra 0) from
// displayed_onset to photodiode AUX1 in the EEG's time base; ..."
std::string timingNotes(const RecordingTiming& t);
// Into a sabci run's recording (a BIDS _eeg.bdf): the measurement as a derivative,
// derivatives/sabci-timing/sub-*/ses-*/eeg/<stem>_timing.json (with the derivative dataset's
// dataset_description.json), and the notes (timingNotes) at the end of the events sidecar's
// `onset` Description, where an analysis that cuts epochs at the onsets reads what to shift them
// by. (Not the EEG JSON: BIDS's schema for it admits no field beyond its own, and the validator
// refuses the file.) Written atomically; every other field kept; a second measurement replaces the
// first's notes.
Status writeTimingSidecars(const RecordingTiming& t);

nlohmann::json lagJson(const LagStats& s);
nlohmann::json eventTimingJson(const EventTiming& t, double histogram_bin_ms = 1.0);

}  // namespace sabci::analysis
