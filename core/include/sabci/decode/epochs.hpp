#pragma once
// Trials for training and cross-validation: epochs cut from recordings at labelled events.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/decode/artefact_gate.hpp"
#include "sabci/decode/recentre.hpp"
#include "sabci/eeg/recording.hpp"

namespace sabci::decode {

// "T1=LHIM,T2=RHIM,T0=REST" or "769=LHIM,770=RHIM": event label -> class name.
using EventMap = std::map<std::string, std::string>;
Result<EventMap> parseEventMap(const std::string& text);

// The paper's acquisition chain (l.254: "band-pass filtered with a fourth order 1-100 Hz
// Butterworth, and a 60 Hz Notch"; dsp::acquisitionChain), run causally over the continuous
// signal from its first sample: offline over each recording before its epochs are cut
// (makeEpochs), online over the stream as it arrives (OnlineDecoder), so both see the same
// samples. Off by default: sabci's pipelines read the recorded signal (docs/decoding.md);
// `train --acquisition` (and --paper-setup) turn it on, and the model says so.
struct AcquisitionChain {
  bool on = false;
  double mains_hz = 60;  // the notch; 0: none
};

struct EpochSet {
  std::vector<std::string> channels;
  double fs = 0;
  std::vector<std::string> classes;             // LHIM, REST, RHIM first (the paper's I = 1, 2, 3), then others
  double window_start_s = 0, window_end_s = 0;  // relative to the cue
  double margin_s = 0;                          // data before the window kept for filter settling
  // data after the window: what a zero-phase filter's backward pass starts from (pipeline.hpp);
  // in a model's layout 0 when no pipeline reads it (the decision then waits for no more)
  double margin_after_s = 0;
  std::vector<Eigen::MatrixXd> data;            // per trial: channels x (margin + window) samples, µV
  std::vector<int> label;                       // index into classes
  std::vector<std::string> source;              // file of each trial
  AcquisitionChain acquisition;                 // what the data went through before it was cut
  // the artefact gate (artefact_gate.hpp): on, `channels` are the recordings' EEG channels only,
  // with the EOG regression (fitted over the recordings) subtracted before the epochs were cut
  ArtefactGate gate;
  // session-to-session transfer (recentre.hpp): on, each trial's samples are whitened by its
  // session's reference (after the gate's regression, before everything else)
  Recentring recentre;
  // per recording (source): up to kLeadIn_s of its signal before its first epoch, as the epochs
  // are (channels, chain, regression): the rest a run's re-centering reference starts from
  std::map<std::string, Eigen::MatrixXd> lead_in;
  std::size_t windowOffset() const { return static_cast<std::size_t>(margin_s * fs + 0.5); }
  std::size_t windowSamples() const { return static_cast<std::size_t>((window_end_s - window_start_s) * fs + 0.5); }
  // An epoch as cut around a cue: it starts samplesBeforeCue() before the cue's sample and holds
  // epochSamples() (margin, window, margin after); makeEpochs and the online decoder cut with these.
  std::int64_t samplesBeforeCue() const { return std::llround((margin_s - window_start_s) * fs); }
  std::int64_t epochSamples() const { return std::llround((margin_s + window_end_s - window_start_s + margin_after_s) * fs); }
  std::size_t size() const { return data.size(); }
  std::vector<int> countPerClass() const;
};

// The margins sabci cuts around a window: 2 s before (the filters settle), 0.5 s after (a
// zero-phase filter's end; a 0.5-3.5 s window then ends with the paper's 4 s stimulus).
inline constexpr double kMarginBefore_s = 2.0, kMarginAfter_s = 0.5;
// Epochs of every mapped event in the recordings (all with the same channels and rate), from
// cue + t0 to cue + t1, with `margin_s` of signal before and `margin_after_s` after (trials too
// close to a recording's start or end skipped).
Result<EpochSet> makeEpochs(const std::vector<eeg::Recording>& recordings, const EventMap& map, double t0_s,
                            double t1_s, double margin_s = kMarginBefore_s,
                            const std::vector<std::string>& only_classes = {}, double margin_after_s = kMarginAfter_s,
                            const AcquisitionChain& acquisition = {}, bool artefact_gate = false);

// The recordings `inputs` name (files; session folders give their runs) cut into epochs: what
// `sabci-cli train`/`r2` and the console's training view load. Errors name the file.
struct LoadedEpochs {
  EpochSet epochs;
  std::vector<std::string> files;
};
// BCI2000/GDF cue codes and sabci's own event values.
inline constexpr const char* kDefaultEventMap =
    "T1=LHIM,T2=RHIM,T0=REST,769=LHIM,770=RHIM,LHIM=LHIM,RHIM=RHIM,REST=REST,"
    "stimulus:LHIM=LHIM,stimulus:RHIM=RHIM,stimulus:REST=REST";  // the last: sabci's XDF markers
// `runs`: which runs of a folder input (eeg::RunSelection; every run by default).
Result<LoadedEpochs> loadEpochs(const std::vector<std::string>& inputs, const std::string& event_map, double t0_s,
                                double t1_s, const std::vector<std::string>& only_classes = {},
                                const eeg::RunSelection& runs = {},
                                const AcquisitionChain& acquisition = {}, bool artefact_gate = false);

}  // namespace sabci::decode
