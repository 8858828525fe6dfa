#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "sabci/decode/lda.hpp"
#include "sabci/decode/pipeline.hpp"
#include "sabci/dsp/iir.hpp"
#include "sabci/dsp/spatial.hpp"

namespace sabci::decode {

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

std::vector<int> pairLabels(const EpochSet& e, const std::vector<std::size_t>& t, int b) {
  std::vector<int> y;
  for (auto i : t) y.push_back(e.label[i] == b ? 1 : 0);
  return y;
}

// Causal band-pass of a whole trial (margin included), then the window only.
MatrixXd bandWindow(const EpochSet& e, std::size_t trial, const dsp::Sos& sos) {
  const MatrixXd& x = e.data[trial];
  std::vector<double> buf(static_cast<std::size_t>(x.size()));
  const auto nc = static_cast<std::size_t>(x.rows()), ns = static_cast<std::size_t>(x.cols());
  for (std::size_t s = 0; s < ns; ++s)
    for (std::size_t c = 0; c < nc; ++c)
      buf[s * nc + c] = x(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(s));
  dsp::SosFilter f(sos, nc);
  f.process(buf.data(), ns);
  const std::size_t off = e.windowOffset(), len = e.windowSamples();
  MatrixXd w(static_cast<Eigen::Index>(nc), static_cast<Eigen::Index>(len));
  for (std::size_t s = 0; s < len; ++s)
    for (std::size_t c = 0; c < nc; ++c)
      w(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(s)) = buf[(off + s) * nc + c];
  return w;
}

MatrixXd covariance(const MatrixXd& x) {
  const MatrixXd c = x.colwise() - x.rowwise().mean();
  MatrixXd cov = c * c.transpose() / static_cast<double>(x.cols());
  return cov;
}

nlohmann::json matrixJson(const MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    std::vector<double> row(static_cast<std::size_t>(m.cols()));
    for (Eigen::Index c = 0; c < m.cols(); ++c) row[static_cast<std::size_t>(c)] = m(r, c);
    j.push_back(row);
  }
  return j;
}
nlohmann::json ldaJson(const Lda& l) {
  return {{"w", std::vector<double>(l.w.data(), l.w.data() + l.w.size())}, {"b", l.b}, {"shrinkage", l.shrinkage}};
}

// ---- the paper's pipeline ----------------------------------------------------------------
class PaperPipeline final : public PairPipeline {
 public:
  explicit PaperPipeline(PipelineOptions o) : o_(o) {}

  void fit(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b) override {
    const auto chosen = o_.chosen_features.find({a, b});
    features_ = chosen != o_.chosen_features.end() && !chosen->second.empty()
                    ? chosen->second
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

  int predict(const EpochSet& e, std::size_t t) const override {
    int votes = 0, n = 0;
    double sum = 0;
    for (const auto& f : subEpochFeatures(e, t)) {
      const double d = lda_.decision(f);
      votes += d > 0;
      sum += d;
      ++n;
    }
    if (2 * votes == n) return sum > 0 ? 1 : 0;  // a tie of the mode: the summed decision decides
    return 2 * votes > n ? 1 : 0;                // the mode of the sub-epochs' labels
  }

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
  std::vector<Feature> features() const override { return features_; }

 private:
  void prepare(const EpochSet& e) {
    sos_.clear();
    rows_.clear();
    for (const auto& f : features_) {
      sos_.push_back(dsp::butterworth(4, dsp::FilterType::kBandPass, e.fs, f.lo_hz, std::min(f.hi_hz, 0.45 * e.fs)));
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
  CspPipeline(std::vector<std::pair<double, double>> bands, int pairs) : bands_(std::move(bands)), pairs_(pairs) {}

  void fit(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b) override {
    filters_.clear();
    sos_.clear();
    std::vector<std::size_t> use;
    for (auto t : train)
      if (e.label[t] == a || e.label[t] == b) use.push_back(t);
    const std::vector<int> y = pairLabels(e, use, b);
    std::vector<std::vector<MatrixXd>> windows(bands_.size());
    for (std::size_t k = 0; k < bands_.size(); ++k) {
      sos_.push_back(dsp::butterworth(4, dsp::FilterType::kBandPass, e.fs, bands_[k].first,
                                      std::min(bands_[k].second, 0.45 * e.fs)));
      const auto nc = static_cast<Eigen::Index>(e.channels.size());
      MatrixXd c[2] = {MatrixXd::Zero(nc, nc), MatrixXd::Zero(nc, nc)};
      int n[2] = {0, 0};
      for (std::size_t i = 0; i < use.size(); ++i) {
        windows[k].push_back(bandWindow(e, use[i], sos_[k]));
        MatrixXd cov = covariance(windows[k].back());
        c[y[i]] += cov / cov.trace();
        ++n[y[i]];
      }
      c[0] /= n[0];
      c[1] /= n[1];
      // C0 w = λ (C0 + C1) w: the extreme eigenvectors maximise the variance of one class
      // relative to the other.
      const MatrixXd comp = c[0] + c[1] + 1e-9 * MatrixXd::Identity(nc, nc) * (c[0] + c[1]).trace();
      Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> es(c[0], comp);
      const MatrixXd& v = es.eigenvectors();  // ascending eigenvalues
      pairs_ = std::min<int>(pairs_, static_cast<int>(nc / 2));
      MatrixXd w(2 * pairs_, nc);
      for (int p = 0; p < pairs_; ++p) {
        w.row(p) = v.col(p).transpose();
        w.row(2 * pairs_ - 1 - p) = v.col(nc - 1 - p).transpose();
      }
      filters_.push_back(w);
    }
    MatrixXd X(static_cast<Eigen::Index>(use.size()), static_cast<Eigen::Index>(bands_.size() * 2 * pairs_));
    for (std::size_t i = 0; i < use.size(); ++i)
      X.row(static_cast<Eigen::Index>(i)) = featuresOf(windows, i).transpose();
    lda_ = fitLda(X, y, true);
  }

  int predict(const EpochSet& e, std::size_t t) const override {
    std::vector<std::vector<MatrixXd>> windows(bands_.size());
    for (std::size_t k = 0; k < bands_.size(); ++k) windows[k].push_back(bandWindow(e, t, sos_[k]));
    return lda_.predict(featuresOf(windows, 0));
  }

  nlohmann::json toJson(const EpochSet&) const override {
    nlohmann::json bands = nlohmann::json::array(), filters = nlohmann::json::array();
    for (std::size_t k = 0; k < bands_.size(); ++k) {
      bands.push_back({bands_[k].first, bands_[k].second});
      filters.push_back(matrixJson(filters_[k]));
    }
    return {{"bands_hz", bands}, {"csp_filters", filters}, {"feature", "log variance"}, {"lda", ldaJson(lda_)}};
  }

 private:
  VectorXd featuresOf(const std::vector<std::vector<MatrixXd>>& windows, std::size_t i) const {
    VectorXd f(static_cast<Eigen::Index>(bands_.size() * 2 * pairs_));
    Eigen::Index at = 0;
    for (std::size_t k = 0; k < bands_.size(); ++k) {
      const MatrixXd z = filters_[k] * windows[k][i];
      const VectorXd var = (z.array().square().rowwise().mean()).matrix();
      const double total = var.sum();
      for (Eigen::Index r = 0; r < var.size(); ++r) f(at++) = std::log(var(r) / total);
    }
    return f;
  }
  std::vector<std::pair<double, double>> bands_;
  int pairs_;
  std::vector<dsp::Sos> sos_;
  std::vector<MatrixXd> filters_;
  Lda lda_;
};

// ---- Riemannian tangent space -------------------------------------------------------------
MatrixXd spdFunction(const MatrixXd& m, double (*f)(double)) {
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(m);
  VectorXd d = es.eigenvalues();
  for (Eigen::Index i = 0; i < d.size(); ++i) d(i) = f(std::max(d(i), 1e-12));
  return es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
}

class RiemannPipeline final : public PairPipeline {
 public:
  void fit(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b) override {
    sos_ = dsp::butterworth(4, dsp::FilterType::kBandPass, e.fs, 8.0, std::min(30.0, 0.45 * e.fs));
    std::vector<std::size_t> use;
    for (auto t : train)
      if (e.label[t] == a || e.label[t] == b) use.push_back(t);
    std::vector<MatrixXd> covs;
    for (auto t : use) covs.push_back(cov(e, t));
    // the log-Euclidean mean as the reference point
    MatrixXd logsum = MatrixXd::Zero(covs[0].rows(), covs[0].cols());
    for (const auto& c : covs) logsum += spdFunction(c, [](double x) { return std::log(x); });
    const MatrixXd ref = spdFunction(logsum / static_cast<double>(covs.size()), [](double x) { return std::exp(x); });
    whiten_ = spdFunction(ref, [](double x) { return 1.0 / std::sqrt(x); });
    MatrixXd X(static_cast<Eigen::Index>(covs.size()), tangentSize(ref.rows()));
    for (std::size_t i = 0; i < covs.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = tangent(covs[i]).transpose();
    lda_ = fitLda(X, pairLabels(e, use, b), true);
  }
  int predict(const EpochSet& e, std::size_t t) const override { return lda_.predict(tangent(cov(e, t))); }
  nlohmann::json toJson(const EpochSet&) const override {
    return {{"band_hz", {8.0, 30.0}}, {"reference_whitening", matrixJson(whiten_)}, {"lda", ldaJson(lda_)}};
  }

 private:
  static Eigen::Index tangentSize(Eigen::Index n) { return n * (n + 1) / 2; }
  MatrixXd cov(const EpochSet& e, std::size_t t) const {
    MatrixXd c = covariance(bandWindow(e, t, sos_));
    c += 1e-6 * c.trace() / static_cast<double>(c.rows()) * MatrixXd::Identity(c.rows(), c.cols());
    return c;
  }
  VectorXd tangent(const MatrixXd& c) const {
    const MatrixXd s = spdFunction(whiten_ * c * whiten_, [](double x) { return std::log(x); });
    VectorXd v(tangentSize(s.rows()));
    Eigen::Index k = 0;
    for (Eigen::Index i = 0; i < s.rows(); ++i)
      for (Eigen::Index j = i; j < s.cols(); ++j) v(k++) = (i == j ? 1.0 : std::sqrt(2.0)) * s(i, j);
    return v;
  }
  dsp::Sos sos_;
  MatrixXd whiten_;
  Lda lda_;
};

}  // namespace

const std::vector<std::string>& pipelineNames() {
  static const std::vector<std::string> n{"paper", "csp", "fbcsp", "riemann"};
  return n;
}

std::unique_ptr<PairPipeline> makePipeline(const std::string& name, const PipelineOptions& o) {
  if (name == "paper") return std::make_unique<PaperPipeline>(o);
  if (name == "csp") return std::make_unique<CspPipeline>(std::vector<std::pair<double, double>>{{8.0, 30.0}}, 3);
  if (name == "fbcsp") {
    std::vector<std::pair<double, double>> bands;
    for (double f = 4; f < 40; f += 4) bands.emplace_back(f, f + 4);
    return std::make_unique<CspPipeline>(bands, 2);
  }
  if (name == "riemann") return std::make_unique<RiemannPipeline>();
  return nullptr;
}

}  // namespace sabci::decode
