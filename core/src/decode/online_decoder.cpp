#include "sabci/decode/online_decoder.hpp"

#include <algorithm>
#include <cmath>

#include "sabci/dsp/spatial.hpp"
#include "sabci/eeg/montage.hpp"

namespace sabci::decode {

namespace {

// A model file is outside input: every field is checked before anything is sized from it, and
// each problem names its field ("pairs[0].features[1].band_hz: ...").
struct ModelError {
  std::string message;
};
[[noreturn]] void fail(const std::string& field, const std::string& problem) { throw ModelError{field + ": " + problem}; }

const nlohmann::json& at(const nlohmann::json& j, const char* key, const std::string& field) {
  if (!j.is_object() || !j.contains(key)) fail(field.empty() ? key : field + "." + key, "missing");
  return j.at(key);
}
double finite(const nlohmann::json& j, const std::string& field, double lo, double hi) {
  if (!j.is_number()) fail(field, "expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v) || v < lo || v > hi) fail(field, "must be a finite number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}
std::string text(const nlohmann::json& j, const std::string& field) {
  if (!j.is_string()) fail(field, "expected a string");
  return j.get<std::string>();
}
// The online decoder drives a controller: its classes are the participant's (LHIM, RHIM, REST).
MiClass miClass(const nlohmann::json& j, const std::string& field) {
  const std::string s = text(j, field);
  const auto c = parseMiClass(s);
  if (!c) fail(field, "'" + s.substr(0, 40) + "' is not LHIM, RHIM or REST");
  return *c;
}
const nlohmann::json& array(const nlohmann::json& j, const std::string& field, std::size_t lo, std::size_t hi) {
  if (!j.is_array() || j.size() < lo || j.size() > hi)
    fail(field, "expected a list of " + std::to_string(lo) + ".." + std::to_string(hi) + " entries");
  return j;
}

}  // namespace

Result<OnlineDecoder> OnlineDecoder::fromModel(const nlohmann::json& m, const std::vector<std::string>& chans,
                                               double fs, double mains) {
  try {
    if (!(fs > 0 && fs <= 1e6)) fail("sampling rate", "the stream's rate must be positive");
    if (text(at(m, "pipeline", ""), "pipeline") != "paper")
      return makeError(ErrorCode::kBadInput, "the online decoder runs 'paper' models");
    OnlineDecoder d;
    for (const auto& c : array(at(m, "classes", ""), "classes", 2, kMaxClasses)) {
      d.classes_.push_back(miClass(c, "classes"));
      if (std::count(d.classes_.begin(), d.classes_.end(), d.classes_.back()) > 1)
        fail("classes", "'" + std::string(name(d.classes_.back())) + "' twice");
    }
    d.channels_ = chans.size();
    d.chain_ = dsp::SosFilter(dsp::acquisitionChain(fs, mains), chans.size());
    d.frame_.assign(chans.size(), 0.0);
    std::vector<std::string> labels;
    for (const auto& c : chans) labels.push_back(eeg::montage::normalise(c));
    const auto& pairs = array(at(m, "pairs", ""), "pairs", 1, kMaxClasses * (kMaxClasses - 1) / 2);
    const auto& first = at(pairs[0], "sub_epochs", "pairs[0]");
    const double length_s = finite(at(first, "length_s", "pairs[0].sub_epochs"), "pairs[0].sub_epochs.length_s", 1e-3, kMaxWindow_s);
    const double step_s = finite(at(first, "step_s", "pairs[0].sub_epochs"), "pairs[0].sub_epochs.step_s", 1e-3, kMaxWindow_s);
    d.window_ = std::max<std::size_t>(1, static_cast<std::size_t>(length_s * fs + 0.5));
    d.step_ = std::max<std::size_t>(1, static_cast<std::size_t>(step_s * fs + 0.5));
    const std::string anchor = first.contains("anchor") ? text(first.at("anchor"), "pairs[0].sub_epochs.anchor") : "inside";
    if (anchor != "inside" && anchor != "ending") fail("pairs[0].sub_epochs.anchor", "expected inside or ending");
    d.ending_ = anchor == "ending";
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const std::string pf = "pairs[" + std::to_string(i) + "]";
      const auto& p = pairs[i];
      PairState ps;
      const auto& cls = array(at(p, "classes", pf), pf + ".classes", 2, 2);
      ps.a = miClass(cls[0], pf + ".classes");
      ps.b = miClass(cls[1], pf + ".classes");
      for (const MiClass c : {ps.a, ps.b})
        if (std::find(d.classes_.begin(), d.classes_.end(), c) == d.classes_.end())
          fail(pf + ".classes", "'" + std::string(name(c)) + "' is not one of the model's classes");
      if (ps.a == ps.b) fail(pf + ".classes", "a pair of one class");
      const auto& features = array(at(p, "features", pf), pf + ".features", 1, kMaxFeatures);
      for (std::size_t k = 0; k < features.size(); ++k) {
        const std::string ff = pf + ".features[" + std::to_string(k) + "]";
        const auto& f = features[k];
        const std::string ch = eeg::montage::normalise(text(at(f, "channel", ff), ff + ".channel"));
        const auto it = std::find(labels.begin(), labels.end(), ch);
        if (it == labels.end()) return makeError(ErrorCode::kBadInput, "the stream has no channel " + ch + " the model needs");
        const auto c = static_cast<std::size_t>(it - labels.begin());
        FeatureState fs_state;
        fs_state.laplacian = dsp::laplacianMatrix(labels, dsp::laplacianFor(labels, c)).row(static_cast<Eigen::Index>(c)).transpose();
        const auto& band = array(at(f, "band_hz", ff), ff + ".band_hz", 2, 2);
        const double lo = finite(band[0], ff + ".band_hz", 0, fs / 2), hi = finite(band[1], ff + ".band_hz", 0, fs / 2);
        const double top = std::min(hi, 0.45 * fs);
        if (!(lo > 0 && lo < top))
          fail(ff + ".band_hz", "expected [low, high] Hz with 0 < low < high and low below " + std::to_string(0.45 * fs));
        fs_state.band = dsp::SosFilter(dsp::butterworth(4, dsp::FilterType::kBandPass, fs, lo, top), 1);
        fs_state.squares.assign(d.window_, 0.0);
        ps.features.push_back(std::move(fs_state));
      }
      const auto& l = at(p, "lda", pf);
      const auto& wj = array(at(l, "w", pf + ".lda"), pf + ".lda.w", ps.features.size(), ps.features.size());
      std::vector<double> w;
      for (const auto& x : wj) w.push_back(finite(x, pf + ".lda.w", -1e12, 1e12));
      ps.lda.w = Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
      ps.lda.b = finite(at(l, "b", pf + ".lda"), pf + ".lda.b", -1e12, 1e12);
      ps.x.resize(static_cast<Eigen::Index>(ps.features.size()));
      d.pairs_.push_back(std::move(ps));
    }
    return d;
  } catch (const ModelError& e) {
    return makeError(ErrorCode::kBadInput, "model: " + e.message);
  } catch (const std::exception& e) {  // a filter that cannot be designed, a JSON type mismatch
    return makeError(ErrorCode::kBadInput, std::string("model: ") + e.what());
  }
}

void OnlineDecoder::beginEpoch(std::int64_t first, std::int64_t end) {
  epoch_start_ = first;
  epoch_end_ = end;
  ready_ = false;
  for (auto& p : pairs_) p.votes_b = p.n = 0;
}

void OnlineDecoder::process(const float* data, std::size_t samples) {
  for (std::size_t s = 0; s < samples; ++s, ++n_) {
    for (std::size_t c = 0; c < channels_; ++c) frame_[c] = data[s * channels_ + c];
    chain_.process(frame_.data(), 1);
    const Eigen::Map<const Eigen::VectorXd> x(frame_.data(), static_cast<Eigen::Index>(channels_));
    for (auto& p : pairs_)
      for (auto& f : p.features) {
        double y = f.laplacian.dot(x);
        f.band.process(&y, 1);
        f.sum += y * y - f.squares[f.at];
        f.squares[f.at] = y * y;
        f.at = (f.at + 1) % f.squares.size();
      }
    // a sub-epoch ends here: each pairwise LDA votes on its window (as SubEpochs::windows places them)
    const std::int64_t since = n_ + 1 - epoch_start_, len = static_cast<std::int64_t>(window_),
                       step = static_cast<std::int64_t>(step_);
    const bool sub_epoch_end = epoch_start_ >= 0 && n_ < epoch_end_ &&
                               (ending_ ? (since > 0 && since % step == 0) : (since >= len && (since - len) % step == 0));
    if (sub_epoch_end) {
      for (auto& p : pairs_) {
        for (std::size_t k = 0; k < p.features.size(); ++k)
          p.x(static_cast<Eigen::Index>(k)) = std::log(std::max(p.features[k].sum, 0.0) / static_cast<double>(window_) + 1e-12);
        p.votes_b += p.lda.decision(p.x) > 0;
        ++p.n;
      }
    }
    if (epoch_start_ >= 0 && n_ + 1 == epoch_end_) ready_ = true;
  }
}

OnlineDecision OnlineDecoder::takeDecision() {
  OnlineDecision d;
  std::vector<int> count(classes_.size(), 0);
  for (const auto& p : pairs_) {
    const MiClass winner = 2 * p.votes_b > p.n ? p.b : p.a;  // the mode of the sub-epoch labels
    d.pairs.push_back({p.a, p.b, p.votes_b, p.n, winner});
    // fromModel checked that every pair's classes are the model's
    ++count[static_cast<std::size_t>(std::find(classes_.begin(), classes_.end(), winner) - classes_.begin())];
  }
  const auto best = std::max_element(count.begin(), count.end());
  const bool unique = std::count(count.begin(), count.end(), *best) == 1;
  if (pairs_.size() == 1 || (unique && *best >= 2)) d.decision = Decision{classes_[static_cast<std::size_t>(best - count.begin())]};
  ready_ = false;
  epoch_start_ = epoch_end_ = -1;
  return d;
}

}  // namespace sabci::decode
