#include "sabci/decode/online_decoder.hpp"

#include <algorithm>
#include <cmath>

#include "sabci/dsp/spatial.hpp"
#include "sabci/eeg/montage.hpp"

namespace sabci::decode {

Result<OnlineDecoder> OnlineDecoder::fromModel(const nlohmann::json& m, const std::vector<std::string>& chans,
                                               double fs, double mains) {
  try {
    if (m.at("pipeline") != "paper") return makeError(ErrorCode::kBadInput, "the online decoder runs 'paper' models");
    OnlineDecoder d;
    d.classes_ = m.at("classes").get<std::vector<std::string>>();
    d.channels_ = chans.size();
    d.chain_ = dsp::SosFilter(dsp::acquisitionChain(fs, mains), chans.size());
    d.frame_.assign(chans.size(), 0.0);
    std::vector<std::string> labels;
    for (const auto& c : chans) labels.push_back(eeg::montage::normalise(c));
    const auto& first = m.at("pairs").at(0).at("sub_epochs");
    d.window_ = static_cast<std::size_t>(first.at("length_s").get<double>() * fs + 0.5);
    d.step_ = std::max<std::size_t>(1, static_cast<std::size_t>(first.at("step_s").get<double>() * fs + 0.5));
    d.ending_ = first.value("anchor", "inside") == "ending";
    for (const auto& p : m.at("pairs")) {
      PairState ps;
      ps.a = p.at("classes").at(0);
      ps.b = p.at("classes").at(1);
      for (const auto& f : p.at("features")) {
        const std::string ch = eeg::montage::normalise(f.at("channel"));
        const auto it = std::find(labels.begin(), labels.end(), ch);
        if (it == labels.end()) return makeError(ErrorCode::kBadInput, "the stream has no channel " + ch + " the model needs");
        const auto c = static_cast<std::size_t>(it - labels.begin());
        FeatureState fs_state;
        fs_state.laplacian = dsp::laplacianMatrix(labels, dsp::laplacianFor(labels, c)).row(static_cast<Eigen::Index>(c)).transpose();
        const auto band = f.at("band_hz").get<std::vector<double>>();
        fs_state.band = dsp::SosFilter(dsp::butterworth(4, dsp::FilterType::kBandPass, fs, band[0], std::min(band[1], 0.45 * fs)), 1);
        fs_state.squares.assign(d.window_, 0.0);
        ps.features.push_back(std::move(fs_state));
      }
      const auto& l = p.at("lda");
      const auto w = l.at("w").get<std::vector<double>>();
      ps.lda.w = Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
      ps.lda.b = l.at("b");
      if (ps.lda.w.size() != static_cast<Eigen::Index>(ps.features.size()))
        return makeError(ErrorCode::kBadInput, "model: LDA weights do not match the features");
      ps.x.resize(static_cast<Eigen::Index>(ps.features.size()));
      d.pairs_.push_back(std::move(ps));
    }
    return d;
  } catch (const nlohmann::json::exception& e) {
    return makeError(ErrorCode::kBadInput, std::string("model file: ") + e.what());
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
    const std::string& winner = 2 * p.votes_b > p.n ? p.b : p.a;  // the mode of the sub-epoch labels
    d.pairs.push_back({p.a, p.b, p.votes_b, p.n, winner});
    ++count[static_cast<std::size_t>(std::find(classes_.begin(), classes_.end(), winner) - classes_.begin())];
  }
  const auto best = std::max_element(count.begin(), count.end());
  const bool unique = std::count(count.begin(), count.end(), *best) == 1;
  d.decision = (pairs_.size() == 1 || (unique && *best >= 2)) ? classes_[static_cast<std::size_t>(best - count.begin())] : "NONE";
  ready_ = false;
  epoch_start_ = epoch_end_ = -1;
  return d;
}

}  // namespace sabci::decode
