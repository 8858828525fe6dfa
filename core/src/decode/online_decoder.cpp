#include "sabci/decode/online_decoder.hpp"

#include "sabci/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <malloc.h>

#include "sabci/eeg/montage.hpp"

namespace sabci::decode {

namespace {
constexpr double kSlack_s = 10.0;                 // the stream may run this far ahead of the epoch's opening
constexpr std::int64_t kMaxBuffered = 32 << 20;  // samples x channels held (256 MB)

// A trial's buffers (the epoch filtered, its products: a few MB) would each be mapped anew from
// the system and page-faulted in, which made one decision in a few take 3-4 times the others
// (bench_decode: fbcsp's worst 15 ms against its mean 4.2 ms). Freed memory is kept in the heap
// instead, for the whole process (glibc's mallopt), once a decoder is made.
void keepFreedMemory() {
  static const bool once = [] {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    return true;
  }();
  (void)once;
}
}  // namespace

Result<OnlineDecoder> OnlineDecoder::fromModel(const nlohmann::json& j, const std::vector<std::string>& chans, double fs) {
  auto m = modelFromJson(j);
  if (!m) return m.error();
  return fromModel(std::move(*m), chans, fs);
}

Result<OnlineDecoder> OnlineDecoder::fromModel(Model m, const std::vector<std::string>& chans, double fs) {
  if (!(fs > 0 && fs <= 1e6)) return makeError(ErrorCode::kBadInput, "the stream's sampling rate must be positive");
  const EpochSet& l = m.layout;
  if (std::abs(fs - l.fs) > 1e-6 * l.fs)
    return makeError(ErrorCode::kBadInput, "the model was trained at " + decimal(l.fs) + " Hz; the stream runs at " +
                                               decimal(fs) + " Hz");
  keepFreedMemory();
  OnlineDecoder d;
  // the participant's classes drive a controller
  for (const auto& c : l.classes) {
    const auto mc = parseMiClass(c);
    if (!mc) return makeError(ErrorCode::kBadInput, "model: classes: '" + c.substr(0, 40) + "' is not LHIM, RHIM or REST");
    d.classes_.push_back(*mc);
  }
  // the channels the model reads, from the stream (by normalised label)
  std::vector<bool> used(l.channels.size(), false);
  for (std::size_t i = 0; i < m.classifier->pairs().size(); ++i)
    for (const auto c : m.classifier->pipeline(i).channelsUsed(l)) used[c] = true;
  std::vector<std::string> labels;
  for (const auto& c : chans) labels.push_back(eeg::montage::normalise(c));
  std::vector<std::string> missing;  // every one, not only the first: the experimenter fixes them all at once
  for (std::size_t c = 0; c < l.channels.size(); ++c) {
    const auto it = std::find(labels.begin(), labels.end(), eeg::montage::normalise(l.channels[c]));
    if (it == labels.end() && used[c] && missing.size() < 64) missing.push_back(l.channels[c].substr(0, 40));
    d.source_.push_back(it == labels.end() ? -1 : static_cast<long>(it - labels.begin()));
  }
  if (l.gate.eog)  // the EOG channels the regression reads (artefact_gate.hpp)
    for (const auto& c : l.gate.eog->eog) {
      const auto it = std::find(labels.begin(), labels.end(), eeg::montage::normalise(c));
      if (it == labels.end() && missing.size() < 64) missing.push_back(c.substr(0, 40));
      d.eog_source_.push_back(it == labels.end() ? -1 : static_cast<long>(it - labels.begin()));
    }
  if (!missing.empty()) {
    std::string list;
    for (const auto& c : missing) list += (list.empty() ? "" : ", ") + c;
    return makeError(ErrorCode::kBadInput, "the stream has no channel" + std::string(missing.size() > 1 ? "s " : " ") +
                                               list + " the model needs");
  }
  d.stream_channels_ = chans.size();
  d.channels_ = l.channels.size();
  // an epoch as makeEpochs cuts it (decode/epochs.cpp)
  d.before_ = l.samplesBeforeCue();
  d.length_ = l.epochSamples();
  if (d.length_ < 1) return makeError(ErrorCode::kBadInput, "model: window_s: the epoch is empty");
  d.capacity_ = d.length_ + std::llround(kSlack_s * fs);
  if (d.capacity_ > kMaxBuffered / static_cast<std::int64_t>(d.channels_))
    return makeError(ErrorCode::kBadInput, "model: the epoch (" + std::to_string(d.length_) + " samples of " +
                                               std::to_string(d.channels_) + " channels) is too long to hold");
  d.ring_.assign(static_cast<std::size_t>(d.capacity_) * d.channels_, 0.0);
  if (l.acquisition.on) {
    try {
      d.acquisition_.emplace(dsp::acquisitionChain(fs, l.acquisition.mains_hz), d.channels_ + d.eog_source_.size());
    } catch (const std::invalid_argument& e) {
      return makeError(ErrorCode::kBadInput, std::string("model: acquisition: ") + e.what());
    }
  }
  d.frame_.assign(d.channels_ + d.eog_source_.size(), 0.0);
  d.trial_ = l;
  d.trial_.data.assign(1, Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(d.channels_), d.length_));
  d.trial_.label.assign(1, 0);
  d.trial_.source.assign(1, "stream");
  if (l.recentre.on) {
    d.reference_.emplace(l.recentre);
    d.raw_ = d.trial_;
  }
  if (m.adaptation.on) {
    if (m.adaptation.pairs.size() != m.classifier->pairs().size())
      return makeError(ErrorCode::kBadInput, "model: adaptation.pairs: not one per pair");
    d.adapter_.emplace(m.adaptation);
  }
  d.model_ = std::move(m);
  return d;
}

void OnlineDecoder::beginEpoch(std::int64_t cue, std::int64_t, std::optional<MiClass> cued) {
  ready_ = false;
  decided_ = {};
  first_ = cue - before_;
  if (first_ < 0 || first_ < n_ - capacity_) {  // the epoch's start is not (or no longer) in the buffer
    decided_.complete = false;
    first_ = -1;
    ready_ = true;
    return;
  }
  cued_ = -1;
  if (cued)
    for (std::size_t i = 0; i < classes_.size(); ++i)
      if (classes_[i] == *cued) cued_ = static_cast<int>(i);
  if (reference_) {
    cue_ = cue;
    reference_due_ = true;
    if (n_ >= cue_) updateReference();
  }
  if (n_ >= first_ + length_) classify();  // the stream is already past the epoch
}

void OnlineDecoder::updateReference() {
  reference_due_ = false;
  const Recentring& r = model_.layout.recentre;
  if (pending_class_ >= 0) reference_->addTrial(windowCovariance(r, raw_, 0), pending_class_);
  pending_class_ = -1;
  const double fs = model_.layout.fs;
  auto cut = [&](std::int64_t from, std::int64_t n) {
    Eigen::MatrixXd m(static_cast<Eigen::Index>(channels_), std::max<std::int64_t>(n, 0));
    fromRing(from, m);
    return m;
  };
  if (!lead_in_taken_) {  // the run's first epoch: the stream before it (makeEpochs' lead_in)
    lead_in_taken_ = true;
    const std::int64_t start = cue_ - before_;
    const std::int64_t lead = std::min<std::int64_t>({start, static_cast<std::int64_t>(std::llround(kLeadIn_s * fs)), start - std::max<std::int64_t>(n_ - capacity_, 0)});
    if (lead > 0) reference_->addLeadIn(cut(start - lead, lead), fs);
  }
  // the rest before the cue: the last rest_s of the epoch's samples before it (recentre.cpp)
  const std::int64_t len = std::min<std::int64_t>(std::llround(r.rest_s * fs), before_);
  reference_->addRest(restCovariance(r, cut(cue_ - len, len), static_cast<std::size_t>(std::max<std::int64_t>(len, 0)), fs));
  reference_->update();
}

void OnlineDecoder::fromRing(std::int64_t from, Eigen::MatrixXd& into) const {
  for (Eigen::Index s = 0; s < into.cols(); ++s) {
    const double* row = &ring_[static_cast<std::size_t>((from + s) % capacity_) * channels_];
    for (std::size_t c = 0; c < channels_; ++c) into(static_cast<Eigen::Index>(c), s) = row[c];
  }
}

void OnlineDecoder::process(const float* data, std::size_t samples) {
  for (std::size_t s = 0; s < samples; ++s) {
    double* row = &ring_[static_cast<std::size_t>(n_ % capacity_) * channels_];
    const float* in = data + s * stream_channels_;
    if (eog_source_.empty()) {
      for (std::size_t c = 0; c < channels_; ++c) row[c] = source_[c] < 0 ? 0.0 : static_cast<double>(in[source_[c]]);
      if (acquisition_) acquisition_->process(row, 1);  // one frame: the same arithmetic as offline's whole run
    } else {  // the model's channels and the EOG's, through the chain, then the regression
      for (std::size_t c = 0; c < channels_; ++c) frame_[c] = source_[c] < 0 ? 0.0 : static_cast<double>(in[source_[c]]);
      for (std::size_t k = 0; k < eog_source_.size(); ++k) frame_[channels_ + k] = static_cast<double>(in[eog_source_[k]]);
      if (acquisition_) acquisition_->process(frame_.data(), 1);
      subtractEog(model_.layout.gate.eog->b, frame_.data() + channels_, frame_.data());
      std::copy(frame_.begin(), frame_.begin() + static_cast<std::ptrdiff_t>(channels_), row);
    }
    ++n_;
    if (reference_due_ && n_ == cue_) updateReference();
    if (first_ >= 0 && n_ == first_ + length_) classify();
  }
}

void OnlineDecoder::classify() {
  Eigen::MatrixXd& x = trial_.data[0];
  fromRing(first_, x);  // channels x length_
  decided_ = {};
  if (reference_) {  // re-centred by the reference of the epoch's cue (recentreCausally offline)
    if (reference_due_) updateReference();
    raw_.data[0].swap(x);  // the samples as cut kept for the reference (no copy), the epoch whitened
    trial_.data[0].noalias() = reference_->whitener(static_cast<Eigen::Index>(channels_)) * raw_.data[0];
  }
  if (const GateVerdict v = judge(model_.layout.gate, trial_, 0); v.rejected) {
    decided_.rejected = v.reason;  // NONE: the arm does not move on an artefact
    for (const auto& [a, b] : model_.classifier->pairs())  // the pairs, none of which voted
      decided_.pairs.push_back({classes_[static_cast<std::size_t>(a)], classes_[static_cast<std::size_t>(b)], 0, 0,
                                classes_[static_cast<std::size_t>(a)]});
    last_first_ = first_;
    first_ = -1;
    ready_ = true;
    return;
  }
  std::vector<int> winners;
  std::vector<double> mean_raw;
  const bool adapting = adapts();
  const auto verdicts = adapting ? model_.classifier->verdicts(trial_, 0, adapter_->offsets(), &mean_raw)
                                 : model_.classifier->verdicts(trial_, 0);
  for (const auto& v : verdicts) {
    const auto a = static_cast<std::size_t>(v.a), b = static_cast<std::size_t>(v.b);
    decided_.pairs.push_back({classes_[a], classes_[b], v.score.votes_b, v.score.sub_epochs,
                              classes_[static_cast<std::size_t>(v.winner())]});
    winners.push_back(v.winner());
  }
  const int best = combineVotes(winners, classes_.size());
  if (best != kNone) decided_.decision = Decision{classes_[static_cast<std::size_t>(best)]};
  // a decided cued trial joins the reference's class-balanced buffer at the next cue (off the
  // decision's path: its covariance is computed then)
  if (reference_ && cued_ >= 0) pending_class_ = cued_;
  // co-adaptation after the decision, for the next trial (adaptation.hpp)
  if (adapting) decided_.adapted = adapter_->update(model_.classifier->pairs(), mean_raw, cued_, model_.layout.classes);
  last_first_ = first_;
  first_ = -1;
  ready_ = true;
}

OnlineDecision OnlineDecoder::takeDecision() {
  OnlineDecision d = std::move(decided_);
  decided_ = {};
  ready_ = false;
  return d;
}

std::optional<Model> OnlineDecoder::adaptedModel() const {
  if (!adapter_ || adapter_->trialsAdapted() == 0) return std::nullopt;
  Model m = model_;
  m.adaptation = adapter_->now();
  return m;
}

}  // namespace sabci::decode
