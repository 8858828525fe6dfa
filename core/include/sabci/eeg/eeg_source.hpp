#pragma once
// The EEG source port: everything that decodes, records or analyses EEG reads it through this.
// Implemented by SimulatedParticipant, FilePlayback and (issue 8) LslInlet; faked in tests.
#include <cstdint>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/time/clock.hpp"

namespace sabci::eeg {

struct StreamInfo {
  std::string name;
  std::string type = "EEG";
  std::vector<std::string> labels;  // normalised 10-20/10-10 names where they are electrode sites
  double sampling_rate_hz = 0.0;
  std::string unit = "uV";
  std::size_t channelCount() const { return labels.size(); }
};

// Samples [first_index, first_index + n) of every channel, sample-major: data[s * channels + c], µV.
// Timestamps are on the session clock: sample i was taken at first_time_s + (i - first_index) / rate.
struct EegChunk {
  std::int64_t first_index = 0;
  double first_time_s = 0.0;
  std::size_t channels = 0;
  std::vector<float> data;
  std::size_t samples() const { return channels ? data.size() / channels : 0; }
  float at(std::size_t sample, std::size_t channel) const { return data[sample * channels + channel]; }
};

struct EegEvent {
  double onset_s = 0.0;  // session clock
  double duration_s = 0.0;
  std::string label;     // e.g. "T1", "769", "StimulusCode=3"
  std::int64_t sample = 0;
};

class EegSource {
 public:
  virtual ~EegSource() = default;
  virtual const StreamInfo& info() const = 0;
  // Starts the stream at the clock's present time (sample 0 is taken then).
  virtual Status start(time::Nanos now) = 0;
  virtual void stop() = 0;
  // Appends to `out` every sample taken up to `now` that was not read yet; returns how many.
  // Sources paced by the clock (simulation, playback) produce exactly those; a live source
  // gives what has arrived.
  virtual Result<std::size_t> read(time::Nanos now, EegChunk& out) = 0;
  // Events the source carries (file annotations, ...) that occurred up to the last read.
  virtual std::vector<EegEvent> takeEvents() { return {}; }
  // What happened to the stream itself since the last call (a gap: label "eeg_gap", its onset
  // and duration on the session clock), for the session's event log.
  virtual std::vector<EegEvent> takeIncidents() { return {}; }
};

}  // namespace sabci::eeg
