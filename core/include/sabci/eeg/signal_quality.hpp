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

// The go/no-go of a montage before (or during) a session, over one window of every channel
// (sample-major, `labels.size()` channels): each channel's channelQuality, and besides
//  - railing: 1 % or more of the window's samples sit at its extreme value (a saturated or
//    clipped amplifier input) - bad;
//  - RMS against the montage: an EEG channel whose RMS is above 4 or below 0.2 times the median of
//    the EEG channels' (a loose electrode; a bridged or shorted one) - fair, bad beyond 10 / 0.05;
//  - EOG, EMG and ECG channels (montage::kindOf) are judged flat and railing only: their size is
//    the eyes' and muscles', not an electrode's fault.
// Go when no EEG channel is bad; `summary` names each channel that is not good and why.
struct QualityCheck {
  std::vector<ChannelQuality> channels;
  bool go = false;
  std::string summary;  // "go" or "no go: C3 flat, T4 railing"; fair channels after "; fair: ..."
};
QualityCheck checkChannels(const std::vector<std::string>& labels, const float* x, std::size_t n, double fs,
                           double mains_hz = 60.0, const QualityLimits& limits = {});

}  // namespace sabci::eeg
