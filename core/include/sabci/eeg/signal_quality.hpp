#pragma once
// Per-channel signal quality for the experimenter's device panel: over the last window of a
// channel, the RMS about the mean (µV), the amplitude of mains interference (µV RMS at the mains
// frequency, by the Goertzel algorithm over the window), and a traffic light: flat or
// disconnected channels, huge drifts and strong line noise are flagged.
#include <cstddef>
#include <string>
#include <vector>

namespace sabci::eeg {

enum class Quality { kGood, kFair, kBad };
const char* qualityName(Quality q);

struct QualityLimits {
  double flat_uv = 0.5;       // RMS below: flat (no contact, or a dead channel)
  double max_rms_uv = 100.0;  // RMS above: bad (loose electrode, drift, movement)
  double fair_rms_uv = 50.0;  // RMS above: fair
  double max_line_uv = 20.0;  // mains RMS above: bad
  double fair_line_uv = 5.0;  // mains RMS above: fair
};

struct ChannelQuality {
  double rms_uv = 0;
  double line_uv = 0;  // RMS of the mains component
  Quality quality = Quality::kGood;
  std::string reason;  // for fair and bad: what is wrong
};

// `x` holds `n` samples of one channel `stride` floats apart (sample-major chunks: stride =
// channel count). The window should hold whole mains periods for an exact line amplitude.
ChannelQuality channelQuality(const float* x, std::size_t n, std::size_t stride, double fs, double mains_hz = 60.0,
                              const QualityLimits& limits = {});

}  // namespace sabci::eeg
