#pragma once
// A trained model on the live stream (section 3.3 online), exactly as it was validated offline:
// when a classification epoch opens at a cue, the decoder cuts from the stream the very epoch
// makeEpochs cuts from a recording for that cue (the model's window around the cue and its margin
// before, the model's channels in the model's order) and runs the model's own pipelines on it:
// the same filters from the same first sample, the same sub-epochs, the same votes (pairScore,
// combineVotes). Its features are therefore the offline features of that trial, for every
// pipeline (tests/decode/online_offline_test.cpp streams recordings in odd chunks and compares).
// The only conditioning is the model's own: its acquisition chain and its artefact gate's EOG
// regression on every sample of the stream, as makeEpochs runs them over a recording, and the
// gate's potato on each epoch (docs/decoding.md, "one signal chain"). A model trained on re-centred
// sessions (recentre.hpp) re-centres the stream's: the reference is estimated from this stream as
// it goes (the rest before each cue, when the cue's sample arrives; each decided cued trial, at
// the next cue), and each epoch is whitened by the reference of its cue before anything else,
// exactly as recentreCausally() does over a recording's trials.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/common/vocabulary.hpp"
#include "sabci/decode/model.hpp"
#include "sabci/dsp/iir.hpp"

namespace sabci::decode {

struct OnlineDecision {
  Decision decision;  // NONE without a 2-of-3 winner, or when the epoch's samples were missing
  using Pair = PairVotes;  // per pair: classes, votes for the second class, sub-epochs, winner
  std::vector<Pair> pairs;
  bool complete = true;  // false: the epoch reached back before the stream's start or out of its buffer
  // the artefact gate rejected the epoch (artefact_gate.hpp): why ("potato z 4.2 > 3"); the
  // decision is then NONE and no pair voted
  std::string rejected;
  // co-adaptation (adaptation.hpp): what this trial changed, "LHIM-RHIM +0 -> -0.031 supervised";
  // empty when nothing did (a model that does not adapt, adaptation frozen, a rejected epoch)
  std::string adapted;
};

class OnlineDecoder {
 public:
  // The model's classes must be the participant's (LHIM, RHIM, REST); the stream must carry the
  // channels the model reads and run at the model's rate. kBadInput naming the problem.
  static Result<OnlineDecoder> fromModel(Model model, const std::vector<std::string>& stream_channels, double fs);
  static Result<OnlineDecoder> fromModel(const nlohmann::json& model, const std::vector<std::string>& stream_channels,
                                         double fs);
  // Feed samples (sample-major, all stream channels).
  void process(const float* data, std::size_t samples);
  // An epoch opens at the stimulus onset, stream sample `cue_sample` (the stimulus ends at
  // `end_sample`; the model's window must end by then, study::Run checks it). The decision is
  // ready once the stream holds the model's window after the cue.
  // `cued`: the class the stimulus cues (a cued run), which the re-centering reference's
  // class-balanced buffer takes the decided trial under; nothing for an uncued trial.
  void beginEpoch(std::int64_t cue_sample, std::int64_t end_sample, std::optional<MiClass> cued = std::nullopt);
  bool decisionReady() const { return ready_; }
  OnlineDecision takeDecision();
  std::int64_t samplesSeen() const { return n_; }
  const Model& model() const { return model_; }
  // A model that adapts (adaptation.hpp; frozen, run/decode --freeze-adaptation, is the model
  // with its adaptation off: the decisions are then the model's without it, exactly).
  bool adapts() const { return adapter_.has_value(); }
  const std::vector<double>* adaptationOffsets() const { return adapter_ ? &adapter_->offsets() : nullptr; }
  // An adaptive decoder that changed something: its model with the adaptation where it is now
  // (each pair's state), for the next run to start from; none otherwise.
  std::optional<Model> adaptedModel() const;
  int adaptationTrials() const { return adapter_ ? adapter_->trialsAdapted() : 0; }
  // The last epoch classified, one trial cut as makeEpochs cuts it: what its features came from.
  const EpochSet& lastEpoch() const { return trial_; }
  // The stream samples of the last epoch: [first, first + length).
  std::int64_t lastEpochFirstSample() const { return last_first_; }

 private:
  void classify();
  void updateReference();  // at the open epoch's cue: the last decided trial, the rest before the cue
  // stream samples [from, from + into.cols()) out of the ring into `into` (channels x samples)
  void fromRing(std::int64_t from, Eigen::MatrixXd& into) const;
  Model model_;
  std::vector<MiClass> classes_;  // the model's classes
  std::vector<long> source_;      // per model channel: its stream channel, or -1 (unread: zeros)
  std::vector<long> eog_source_;  // per EOG channel of the model's regression: its stream channel
  std::vector<double> frame_;     // one sample: the model's channels, then the EOG channels
  std::size_t stream_channels_ = 0, channels_ = 0;
  std::vector<double> ring_;  // capacity_ samples x channels_
  // the model's acquisition chain on the stream, from its first sample (epochs.hpp), when it has one
  std::optional<dsp::SosFilter> acquisition_;
  std::int64_t capacity_ = 0, n_ = 0;
  std::int64_t before_ = 0, length_ = 0;  // an epoch: cue - before_, length_ samples
  std::int64_t first_ = -1, last_first_ = -1;  // the open epoch's first sample
  bool ready_ = false;
  OnlineDecision decided_;
  EpochSet trial_;
  // re-centering (the model's layout.recentre on): the stream's reference, the open epoch's cue
  // and cued class index (-1: uncued), the last decided trial's raw samples
  std::optional<SessionReference> reference_;
  std::int64_t cue_ = -1;
  bool reference_due_ = false, lead_in_taken_ = false;
  int cued_ = -1, pending_class_ = -1;
  EpochSet raw_;
  std::optional<Adapter> adapter_;  // the run's co-adaptive offsets, from the model's
};

}  // namespace sabci::decode
