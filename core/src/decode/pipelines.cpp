#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "sabci/decode/lda.hpp"
#include "sabci/decode/pipeline.hpp"
#include "sabci/dsp/iir.hpp"
#include "sabci/dsp/spatial.hpp"
#include "model_fields.hpp"
#include "pipeline_parts.hpp"

namespace sabci::decode {

PairScore pairScore(const std::vector<double>& decisions) {
  PairScore s;
  for (const double d : decisions) {
    s.votes_b += d > 0;
    s.sum += d;
    ++s.sub_epochs;
  }
  // the mode of the sub-epochs' labels; a tie: the summed decision decides
  s.winner = 2 * s.votes_b == s.sub_epochs ? (s.sum > 0 ? 1 : 0) : (2 * s.votes_b > s.sub_epochs ? 1 : 0);
  return s;
}

PairScore PairPipeline::score(const EpochSet& e, std::size_t trial) const {
  std::vector<double> d;
  for (const auto& f : featureVectors(e, trial)) d.push_back(decision(f));
  return pairScore(d);
}

PairScore PairPipeline::score(const EpochSet& e, std::size_t trial, double offset, double* mean_raw) const {
  std::vector<double> d;
  double sum = 0;
  for (const auto& f : featureVectors(e, trial)) {
    d.push_back(decision(f));
    sum += d.back();
    d.back() += offset;
  }
  if (mean_raw) *mean_raw = d.empty() ? 0.0 : sum / static_cast<double>(d.size());
  return pairScore(d);
}

std::vector<std::size_t> PairPipeline::channelsUsed(const EpochSet& layout) const {
  std::vector<std::size_t> all(layout.channels.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

std::vector<std::pair<std::size_t, std::size_t>> SubEpochs::windows(const EpochSet& e) const {
  const auto len = static_cast<std::size_t>(length_s * e.fs + 0.5);
  const double step = step_s * e.fs;
  const std::size_t off = e.windowOffset(), total = e.windowSamples();
  std::vector<std::pair<std::size_t, std::size_t>> w;
  if (anchor == Anchor::kInside) {
    for (int k = 0; k < count; ++k) {
      const auto start = off + static_cast<std::size_t>(std::lround(k * step));
      if (start + len > off + total) break;
      w.emplace_back(start, len);
    }
    if (w.empty()) w.emplace_back(off, std::min(len, total));  // a window shorter than a sub-epoch
  } else {
    for (int k = 0; k < count; ++k) {
      const auto end = off + static_cast<std::size_t>(std::lround((k + 1) * step));
      if (end > off + total) break;
      if (end < len) continue;  // not enough margin before it
      w.emplace_back(end - len, len);
    }
  }
  return w;
}

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using namespace parts;

// ---- the paper's pipeline ----------------------------------------------------------------
// The paper's maps: 1-70 Hz on the raw channels (the Laplacian comes after selection).
R2Options paperMapOptions() {
  R2Options o;
  o.laplacian = false;
  return o;
}

class PaperPipeline final : public PairPipeline {
 public:
  explicit PaperPipeline(PipelineOptions o) : o_(o) {}

  void fit(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b) override {
    const auto chosen = o_.chosen_features.find({a, b});
    features_ = chosen != o_.chosen_features.end() && !chosen->second.empty()
                    ? chosen->second
                    : o_.paper_procedure ? selectPaperFeatures(r2Map(e, a, b, paperMapOptions(), train))
                                         : selectFeatures(r2Map(e, a, b, R2Options{}, train), o_.paper_features);
    prepare(e);
    std::vector<VectorXd> rows;
    std::vector<int> y;
    for (auto t : train) {
      if (e.label[t] != a && e.label[t] != b) continue;
      for (const auto& f : subEpochFeatures(e, t)) {
        rows.push_back(f);
        y.push_back(e.label[t] == b ? 1 : 0);
      }
    }
    MatrixXd X(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(features_.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
    lda_ = fitLda(X, y, o_.paper_shrinkage);
  }

  std::vector<VectorXd> featureVectors(const EpochSet& e, std::size_t t) const override { return subEpochFeatures(e, t); }
  double decision(const VectorXd& f) const override { return lda_.decision(f); }

  nlohmann::json toJson(const EpochSet& e) const override {
    nlohmann::json f = nlohmann::json::array();
    for (const auto& ft : features_)
      f.push_back({{"channel", e.channels[ft.channel]}, {"band_hz", {ft.lo_hz, ft.hi_hz}}, {"r2", ft.r2}});
    return {{"features", f},
            {"spatial_filter", "laplacian"},
            {"band_pass", "butterworth order 4"},
            {"sub_epochs",
             {{"length_s", o_.sub_epochs.length_s},
              {"step_s", o_.sub_epochs.step_s},
              {"count", o_.sub_epochs.count},
              {"anchor", o_.sub_epochs.anchor == SubEpochs::Anchor::kInside ? "inside" : "ending"}}},
            {"lda", ldaJson(lda_)}};
  }
  void load(const nlohmann::json& p, const EpochSet& layout, const std::string& pf) override {
    using namespace fields;
    const auto& se = at(p, "sub_epochs", pf);
    const std::string sf = join(pf, "sub_epochs");
    o_.sub_epochs.length_s = finite(at(se, "length_s", sf), sf + ".length_s", 1e-3, kMaxSubEpoch_s);
    o_.sub_epochs.step_s = finite(at(se, "step_s", sf), sf + ".step_s", 1e-3, kMaxSubEpoch_s);
    if (se.contains("count")) o_.sub_epochs.count = integer(se.at("count"), sf + ".count", 1, 4096);
    const std::string anchor = se.contains("anchor") ? text(se.at("anchor"), sf + ".anchor") : "inside";
    if (anchor != "inside" && anchor != "ending") fail(sf + ".anchor", "expected inside or ending");
    o_.sub_epochs.anchor = anchor == "inside" ? SubEpochs::Anchor::kInside : SubEpochs::Anchor::kEnding;
    const auto& fj = array(at(p, "features", pf), pf + ".features", 1, kMaxFeatures);
    features_.clear();
    for (std::size_t k = 0; k < fj.size(); ++k) {
      const std::string ff = item(pf + ".features", k);
      Feature f;
      const std::string ch = text(at(fj[k], "channel", ff), ff + ".channel");
      const auto it = std::find(layout.channels.begin(), layout.channels.end(), ch);
      if (it == layout.channels.end()) fail(ff + ".channel", "'" + ch.substr(0, 40) + "' is not one of the model's channels");
      f.channel = static_cast<std::size_t>(it - layout.channels.begin());
      std::tie(f.lo_hz, f.hi_hz) = bandFromJson(at(fj[k], "band_hz", ff), ff + ".band_hz", layout.fs);
      if (fj[k].contains("r2")) f.r2 = finite(fj[k].at("r2"), ff + ".r2", -1, 1);
      features_.push_back(f);
    }
    lda_ = ldaFromJson(p, pf, features_.size());
    prepare(layout);
  }
  std::vector<Feature> features() const override { return features_; }
  std::vector<std::size_t> channelsUsed(const EpochSet&) const override {
    std::vector<std::size_t> used;
    for (const auto& r : rows_)
      for (Eigen::Index c = 0; c < r.size(); ++c)
        if (r(c) != 0 && std::find(used.begin(), used.end(), static_cast<std::size_t>(c)) == used.end())
          used.push_back(static_cast<std::size_t>(c));
    std::sort(used.begin(), used.end());
    return used;
  }
  static constexpr std::size_t kMaxFeatures = 256;
  static constexpr double kMaxSubEpoch_s = 30.0;

 private:
  void prepare(const EpochSet& e) {
    sos_.clear();
    rows_.clear();
    for (const auto& f : features_) {
      sos_.push_back(bandPass(e.fs, f.lo_hz, f.hi_hz));
      rows_.push_back(dsp::laplacianMatrix(e.channels, dsp::laplacianFor(e.channels, f.channel))
                          .row(static_cast<Eigen::Index>(f.channel)));
    }
  }
  std::vector<VectorXd> subEpochFeatures(const EpochSet& e, std::size_t t) const {
    const MatrixXd& x = e.data[t];
    const auto win = o_.sub_epochs.windows(e);
    std::vector<VectorXd> out(win.size(), VectorXd(static_cast<Eigen::Index>(features_.size())));
    for (std::size_t k = 0; k < features_.size(); ++k) {
      const Eigen::RowVectorXd lap = rows_[k] * x;  // the Laplacian of the feature's channel
      std::vector<double> y(lap.data(), lap.data() + lap.size());
      dsp::SosFilter f(sos_[k], 1);
      f.process(y.data(), y.size());
      for (std::size_t w = 0; w < win.size(); ++w) {
        double p = 0;
        for (std::size_t s = win[w].first; s < win[w].first + win[w].second; ++s) p += y[s] * y[s];
        out[w](static_cast<Eigen::Index>(k)) = std::log(p / static_cast<double>(win[w].second) + 1e-12);
      }
    }
    return out;
  }
  PipelineOptions o_;
  std::vector<Feature> features_;
  std::vector<dsp::Sos> sos_;
  std::vector<Eigen::RowVectorXd> rows_;
  Lda lda_;
};

// ---- CSP (and the filter bank) ----------------------------------------------------------
class CspPipeline final : public PairPipeline {
 public:
  CspPipeline(std::vector<std::pair<double, double>> bands, int pairs, Phase phase, std::shared_ptr<TrialCache> cache)
      : bands_(std::move(bands)), pairs_(pairs), phase_(phase), cache_(std::move(cache)) {}

  void fit(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b) override {
    filters_.clear();
    sos_.clear();
    std::vector<std::size_t> use;
    for (auto t : train)
      if (e.label[t] == a || e.label[t] == b) use.push_back(t);
    const std::vector<int> y = pairLabels(e, use, b);
    const auto nc = static_cast<Eigen::Index>(e.channels.size());
    for (std::size_t k = 0; k < bands_.size(); ++k) {
      sos_.push_back(bandPass(e.fs, bands_[k].first, bands_[k].second));
      // each class's covariance: its trials' band-passed windows end to end, Ledoit-Wolf shrunk
      // (MNE's CSP(reg='ledoit_wolf') on the concatenated epochs)
      MatrixXd c[2];
      for (int cls = 0; cls < 2; ++cls) {
        MatrixXd sum = MatrixXd::Zero(nc, nc);
        double fourth = 0, samples = 0;
        for (std::size_t i = 0; i < use.size(); ++i) {
          if (y[i] != cls) continue;
          const MatrixXd m = moments(e, use[i], k);
          sum += m.leftCols(nc);
          fourth += m(0, nc);
          samples += m(1, nc);
        }
        c[cls] = ledoitWolf(sum / samples, fourth, samples);
      }
      // C0 w = λ (C0 + C1) w: the extreme eigenvectors maximise the variance of one class
      // relative to the other.
      Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> es(c[0], c[0] + c[1]);
      const MatrixXd& v = es.eigenvectors();  // ascending eigenvalues
      pairs_ = std::min<int>(pairs_, static_cast<int>(nc / 2));
      MatrixXd w(2 * pairs_, nc);
      for (int p = 0; p < pairs_; ++p) {
        w.row(p) = v.col(p).transpose();
        w.row(2 * pairs_ - 1 - p) = v.col(nc - 1 - p).transpose();
      }
      filters_.push_back(w);
    }
    stack();
    MatrixXd X(static_cast<Eigen::Index>(use.size()), static_cast<Eigen::Index>(bands_.size() * 2 * pairs_));
    for (std::size_t i = 0; i < use.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = featureVectors(e, use[i])[0].transpose();
    lda_ = fitLda(X, y, true);
  }

  // The spatial filters first, then the band-pass (both linear: the same signal as filtering
  // every channel, for 2 x pairs signals instead of every channel).
  std::vector<VectorXd> featureVectors(const EpochSet& e, std::size_t t) const override {
    VectorXd f(static_cast<Eigen::Index>(bands_.size() * 2 * pairs_));
    const bool folds = cache_ && cache_->serves(e);  // a fold's trial: wᵀ (X Xᵀ / n) w from its moments
    MatrixXd all;
    if (!folds)  // every band's spatial filters in one product, then each row through its band's band-pass
      all = bandWindow(stacked_ * e.data[t], e.windowOffset(), e.windowSamples(), row_sos_, phase_);
    Eigen::Index at = 0;
    for (std::size_t k = 0; k < bands_.size(); ++k) {
      VectorXd var(2 * pairs_);
      if (folds) {
        const MatrixXd m = moments(e, t, k);
        const auto nc = m.rows();
        var = (filters_[k] * m.leftCols(nc)).cwiseProduct(filters_[k]).rowwise().sum() / m(1, nc);
      } else {
        var = all.middleRows(static_cast<Eigen::Index>(k) * 2 * pairs_, 2 * pairs_).array().square().rowwise().mean().matrix();
      }
      const double total = var.sum();
      for (Eigen::Index r = 0; r < var.size(); ++r) f(at++) = std::log(var(r) / total);
    }
    return {f};
  }
  double decision(const VectorXd& f) const override { return lda_.decision(f); }
  bool readsAfterWindow() const override { return phase_ == Phase::kZeroPhase; }

  nlohmann::json toJson(const EpochSet&) const override {
    nlohmann::json bands = nlohmann::json::array(), filters = nlohmann::json::array();
    for (std::size_t k = 0; k < bands_.size(); ++k) {
      bands.push_back({bands_[k].first, bands_[k].second});
      filters.push_back(matrixJson(filters_[k]));
    }
    return {{"bands_hz", bands},       {"filter", phaseJson(phase_)}, {"csp_filters", filters},
            {"feature", "log variance"}, {"lda", ldaJson(lda_)}};
  }
  void load(const nlohmann::json& p, const EpochSet& layout, const std::string& pf) override {
    using namespace fields;
    const auto& bj = array(at(p, "bands_hz", pf), pf + ".bands_hz", 1, 64);
    const auto& fj = array(at(p, "csp_filters", pf), pf + ".csp_filters", bj.size(), bj.size());
    const auto nc = static_cast<long>(layout.channels.size());
    bands_.clear();
    sos_.clear();
    filters_.clear();
    for (std::size_t k = 0; k < bj.size(); ++k) {
      bands_.push_back(bandFromJson(bj[k], item(pf + ".bands_hz", k), layout.fs));
      sos_.push_back(bandPass(layout.fs, bands_[k].first, bands_[k].second));
      filters_.push_back(matrix(fj[k], item(pf + ".csp_filters", k), k == 0 ? -1 : 2 * pairs_, nc));
      if (k == 0) {
        if (filters_[0].rows() % 2 != 0 || filters_[0].rows() > nc)
          fail(item(pf + ".csp_filters", 0), "expected an even number of filters, at most one per channel");
        pairs_ = static_cast<int>(filters_[0].rows() / 2);
      }
    }
    lda_ = ldaFromJson(p, pf, bands_.size() * 2 * static_cast<std::size_t>(pairs_));
    phase_ = phaseFromJson(p, pf, layout, sos_[0]);
    stack();
  }

 private:
  // A trial's band-passed window x (channels x n samples) in band k as [x xᵀ | Σ‖x_s‖⁴, n]: the
  // sums the class covariances and their Ledoit-Wolf shrinkage need (nc x nc + 2; the fourth
  // moment at (0, nc), n at (1, nc)).
  MatrixXd moments(const EpochSet& e, std::size_t t, std::size_t k) const {
    return cached(cache_, e, t, bandKey("csp moments", bands_[k], phase_), [&] {
      const MatrixXd x = bandWindow(e, t, sos_[k], phase_);
      const auto nc = x.rows();
      MatrixXd m = MatrixXd::Zero(nc, nc + 2);
      m.leftCols(nc).noalias() = x * x.transpose();
      m(0, nc) = x.colwise().squaredNorm().array().square().sum();
      m(1, nc) = static_cast<double>(x.cols());
      return m;
    });
  }
  // scikit-learn's ledoit_wolf(assume_centered=True) from S = Σ x xᵀ / n and Σ‖x‖⁴ over n samples:
  // shrinkage min(β, δ) / δ with β = (Σ‖x‖⁴ / n - ‖S‖²) / (p n), δ = ‖S - μI‖² / p, μ = tr S / p
  // (Ledoit and Wolf 2004); the band-passed signals' mean is taken as zero.
  static MatrixXd ledoitWolf(const MatrixXd& s, double fourth, double n) {
    const double p = static_cast<double>(s.rows()), mu = s.trace() / p;
    MatrixXd centred = s;
    centred.diagonal().array() -= mu;
    const double delta = centred.squaredNorm() / p;
    const double beta = std::min((fourth / n - s.squaredNorm()) / (p * n), delta);
    const double shrink = delta > 0 ? std::max(beta, 0.0) / delta : 0.0;
    MatrixXd c = (1 - shrink) * s;
    c.diagonal().array() += shrink * mu;
    return c;
  }
  void stack() {
    stacked_.resize(static_cast<Eigen::Index>(filters_.size()) * 2 * pairs_, filters_.empty() ? 0 : filters_[0].cols());
    row_sos_.clear();
    for (std::size_t k = 0; k < filters_.size(); ++k) {
      stacked_.middleRows(static_cast<Eigen::Index>(k) * 2 * pairs_, 2 * pairs_) = filters_[k];
      row_sos_.insert(row_sos_.end(), static_cast<std::size_t>(2 * pairs_), sos_[k]);
    }
  }
  std::vector<std::pair<double, double>> bands_;
  int pairs_;
  Phase phase_;
  std::shared_ptr<TrialCache> cache_;
  std::vector<dsp::Sos> sos_;
  std::vector<MatrixXd> filters_;
  MatrixXd stacked_;  // filters_ one above the other
  std::vector<dsp::Sos> row_sos_;  // the band-pass of each of stacked_'s rows
  Lda lda_;
};

}  // namespace

const std::vector<std::string>& pipelineNames() {
  static const std::vector<std::string> n{"paper", "csp", "fbcsp", "riemann", "ts-lr", "ts-en", "acm", "mdm"};
  return n;
}

std::string pipelineNamesText() {
  std::string list;
  for (const auto& n : pipelineNames()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

std::vector<Feature> sharedPaperFeatures(const EpochSet& e, const std::vector<std::size_t>& train) {
  // each map's own ranked Table III selection
  std::vector<std::vector<Feature>> ranked;
  const int n = static_cast<int>(e.classes.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) ranked.push_back(selectPaperFeatures(r2Map(e, a, b, paperMapOptions(), train)));
  const PaperSelection rules;
  std::vector<Feature> out;
  auto overlaps = [&out](const Feature& f) {
    return std::any_of(out.begin(), out.end(), [&f](const Feature& g) {
      return g.channel == f.channel && f.lo_hz < g.hi_hz && g.lo_hz < f.hi_hz;
    });
  };
  // the best of every map in turn (in a round, the higher r² first), no band overlapping an
  // earlier one on its channel, up to the rules' maximum
  for (std::size_t round = 0; out.size() < static_cast<std::size_t>(rules.max_features); ++round) {
    std::vector<Feature> turn;
    for (const auto& r : ranked)
      if (round < r.size()) turn.push_back(r[round]);
    if (turn.empty()) break;
    std::stable_sort(turn.begin(), turn.end(), [](const Feature& x, const Feature& y) { return x.r2 > y.r2; });
    for (const auto& f : turn)
      if (out.size() < static_cast<std::size_t>(rules.max_features) && !overlaps(f)) out.push_back(f);
  }
  return out;
}

PipelineOptions optionsForPairs(const std::string& pipeline, const EpochSet& e, const std::vector<std::size_t>& train,
                                PipelineOptions o) {
  if (pipeline != "paper" || !o.paper_procedure || o.paper_feature_set != PipelineOptions::FeatureSet::kPerSession ||
      !o.chosen_features.empty())
    return o;
  const auto shared = sharedPaperFeatures(e, train);
  const int n = static_cast<int>(e.classes.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) o.chosen_features[{a, b}] = shared;
  return o;
}

std::unique_ptr<PairPipeline> makePipeline(const std::string& name, const PipelineOptions& o) {
  if (name == "paper") return std::make_unique<PaperPipeline>(o);
  const Phase phase = o.zero_phase ? Phase::kZeroPhase : Phase::kCausal;
  if (name == "csp") return std::make_unique<CspPipeline>(std::vector<std::pair<double, double>>{{8.0, 30.0}}, 2, phase, o.cache);
  if (name == "fbcsp") {
    std::vector<std::pair<double, double>> bands;
    for (double f = 4; f < 40; f += 4) bands.emplace_back(f, f + 4);
    return std::make_unique<CspPipeline>(bands, 2, phase, o.cache);
  }
  if (name == "riemann") return parts::makeRiemannPipeline(phase, o.cache);
  if (name == "ts-lr") return parts::makeTangentSpacePipeline(phase, o.cache, false);
  if (name == "ts-en") return parts::makeTangentSpacePipeline(phase, o.cache, true);
  if (name == "acm") return parts::makeTangentSpacePipeline(phase, o.cache, false, true, o.acm_order, o.acm_lag);
  if (name == "mdm") return parts::makeMdmPipeline(phase, o.cache);
  return nullptr;
}

}  // namespace sabci::decode
