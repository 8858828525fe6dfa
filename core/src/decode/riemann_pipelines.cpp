// The pipelines on covariance matrices of the 8-30 Hz band-passed window (Barachant et al. 2012;
// MOABB's Riemannian pipelines):
//   riemann: sample covariance (+1e-6 trace/n I), tangent space at the log-Euclidean mean,
//            shrinkage LDA;
//   ts-lr:   OAS covariance, tangent space at the affine-invariant (Riemannian) mean, logistic
//            regression with C = 1 (L2; MOABB's TS+LR);
//   ts-en:   the same with the elastic net, l1_ratio 0.15, C = 1;
//   acm:     ts-lr on the augmented covariance (a time-delay embedding of the channels; order and
//            lag chosen by nested 3-fold CV in each training set; MOABB's ACM+TS+SVM, with
//            logistic regression in place of the SVM);
//   mdm:     OAS covariance, minimum distance to each class's Riemannian mean (the decision:
//            δ²(C, M_a) - δ²(C, M_b), > 0 nearer b).
#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <random>

#include "model_fields.hpp"
#include "pipeline_parts.hpp"
#include "sabci/decode/classifier.hpp"
#include "sabci/decode/logistic.hpp"
#include "sabci/linalg/spd.hpp"

namespace sabci::decode::parts {

namespace {

double logOf(double x) { return std::log(x); }
double invSqrtOf(double x) { return 1.0 / std::sqrt(x); }

constexpr std::pair<double, double> kBand{8.0, 30.0};
// ‖J‖ at which a cross-validation fold's Riemannian means stop (pyriemann and the references:
// 1e-9): every fold's accuracy and AUC on the shared recordings is the same as at 1e-9.
constexpr double kFoldTolerance = 1e-6;

// The Riemannian mean of the trials `use` (covariances `covs`; `cov(t)` is any trial's, cached under
// `key`) and their logs at it. A cross-validation fold's mean starts from the mean of all the
// session's trials (found once, whatever their class), where each trial's log is found once too:
// the first round costs no decomposition, and the fold's mean, a few trials away (or a class's, a
// class away), is a few rounds away. The start changes where the iteration begins, not the mean it
// converges to (within the tolerance): no label and no test trial reaches a fold's model. Without a
// cache (a model trained once, or online), from the log-Euclidean mean of `covs`, to 1e-9.
MeanAndLogs meanFromSession(const std::shared_ptr<TrialCache>& cache, const EpochSet& e, const std::string& key,
                            const std::function<MatrixXd(std::size_t)>& cov, const std::vector<std::size_t>& use,
                            const std::vector<MatrixXd>& covs) {
  if (!cache || !cache->serves(e)) {
    std::vector<MatrixXd> logs;
    for (const auto& c : covs) logs.push_back(spdFunction(c, logOf));
    return riemannianMeanAndLogs(covs, logEuclideanMean(logs));
  }
  const MatrixXd session = cached(cache, e, e.size(), key + " session mean", [&] {
    std::vector<MatrixXd> all, logs;
    for (std::size_t t = 0; t < e.size(); ++t) {
      all.push_back(cov(t));
      logs.push_back(spdFunction(all.back(), logOf));
    }
    return riemannianMeanAndLogs(all, logEuclideanMean(logs)).mean;
  });
  const MatrixXd whiten =
      cached(cache, e, e.size(), key + " session whitening", [&] { return spdFunction(session, invSqrtOf); });
  std::vector<MatrixXd> at_session;
  for (std::size_t i = 0; i < use.size(); ++i)
    at_session.push_back(cached(cache, e, use[i], key + " log at the session mean",
                                [&] { return spdFunction(linalg::congruence(whiten, covs[i]), logOf); }));
  return riemannianMeanAndLogs(covs, session, kFoldTolerance, 50, &at_session);
}

class RiemannPipeline final : public PairPipeline {
 public:
  RiemannPipeline(Phase phase, std::shared_ptr<TrialCache> cache) : phase_(phase), cache_(std::move(cache)) {}
  void fit(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b) override {
    sos_ = bandPass(e.fs, band_.first, band_.second);
    const auto use = pairTrials(e, train, a, b);
    std::vector<MatrixXd> covs, logs;
    for (auto t : use) {
      covs.push_back(cov(e, t));
      logs.push_back(cached(cache_, e, t, bandKey("covariance log", band_, phase_),
                            [&] { return spdFunction(covs.back(), logOf); }));
    }
    // the log-Euclidean mean as the reference point
    whiten_ = spdFunction(logEuclideanMean(logs), invSqrtOf);
    MatrixXd X(static_cast<Eigen::Index>(covs.size()), tangentSize(whiten_.rows()));
    for (std::size_t i = 0; i < covs.size(); ++i)
      X.row(static_cast<Eigen::Index>(i)) = tangentVector(whiten_, covs[i]).transpose();
    lda_ = fitLda(X, pairLabels(e, use, b), true);
  }
  std::vector<VectorXd> featureVectors(const EpochSet& e, std::size_t t) const override {
    return {tangentVector(whiten_, cov(e, t))};
  }
  double decision(const VectorXd& f) const override { return lda_.decision(f); }
  bool readsAfterWindow() const override { return phase_ == Phase::kZeroPhase; }
  nlohmann::json toJson(const EpochSet&) const override {
    return {{"band_hz", {band_.first, band_.second}},
            {"filter", phaseJson(phase_)},
            {"reference_whitening", matrixJson(whiten_)},
            {"lda", ldaJson(lda_)}};
  }
  void load(const nlohmann::json& p, const EpochSet& layout, const std::string& pf) override {
    using namespace fields;
    band_ = bandFromJson(at(p, "band_hz", pf), pf + ".band_hz", layout.fs);
    sos_ = bandPass(layout.fs, band_.first, band_.second);
    const auto nc = static_cast<long>(layout.channels.size());
    whiten_ = matrix(at(p, "reference_whitening", pf), pf + ".reference_whitening", nc, nc);
    lda_ = ldaFromJson(p, pf, static_cast<std::size_t>(tangentSize(nc)));
    phase_ = phaseFromJson(p, pf, layout, sos_);
  }

 private:
  MatrixXd cov(const EpochSet& e, std::size_t t) const {
    return cached(cache_, e, t, bandKey("covariance", band_, phase_), [&] {
      MatrixXd c = covariance(bandWindow(e, t, sos_, phase_));
      c += 1e-6 * c.trace() / static_cast<double>(c.rows()) * MatrixXd::Identity(c.rows(), c.cols());
      return c;
    });
  }
  Phase phase_;
  std::shared_ptr<TrialCache> cache_;
  std::pair<double, double> band_ = kBand;
  dsp::Sos sos_;
  MatrixXd whiten_;
  Lda lda_;
};

// ts-lr, ts-en and acm: tangent space + logistic regression, on the channels (order 1) or on
// their time-delay embedding (Carrara and Papadopoulo 2023's augmented covariance): `order`
// copies of the band-passed channels, the k-th delayed by k x lag samples (the delays reach into
// the epoch's margin, so the window's own samples stay the window's).
class TangentSpacePipeline final : public PairPipeline {
 public:
  TangentSpacePipeline(Phase phase, std::shared_ptr<TrialCache> cache, bool elastic_net, bool augmented, int order,
                       int lag)
      : phase_(phase), cache_(std::move(cache)), augmented_(augmented), fixed_order_(order), fixed_lag_(lag) {
    options_.l1_ratio = elastic_net ? 0.15 : 0.0;
  }
  void fit(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b) override {
    sos_ = bandPass(e.fs, band_.first, band_.second);
    const auto use = pairTrials(e, train, a, b);
    if (augmented_ && fixed_order_ > 0) {
      order_ = fixed_order_;
      lag_ = std::max(1, fixed_lag_);
    } else if (augmented_) {
      chooseEmbedding(e, use, b);
    }
    fitWith(e, use, b);
  }
  std::vector<VectorXd> featureVectors(const EpochSet& e, std::size_t t) const override {
    return {tangentVector(whiten_, embeddedCovariance(e, t))};
  }
  double decision(const VectorXd& f) const override { return lr_.decision(f); }
  bool readsAfterWindow() const override { return phase_ == Phase::kZeroPhase; }
  nlohmann::json toJson(const EpochSet&) const override {
    nlohmann::json j = {{"band_hz", {band_.first, band_.second}},
                        {"filter", phaseJson(phase_)},
                        {"covariance", "oas"},
                        {"reference", "riemannian mean"},
                        {"reference_whitening", matrixJson(whiten_)},
                        {"logistic",
                         {{"w", std::vector<double>(lr_.w.data(), lr_.w.data() + lr_.w.size())},
                          {"b", lr_.b},
                          {"c", options_.c},
                          {"l1_ratio", options_.l1_ratio}}}};
    if (augmented_)
      j["embedding"] = {
          {"order", order_}, {"lag_samples", lag_}, {"chosen_by", fixed_order_ > 0 ? "given" : "nested 3-fold CV"}};
    return j;
  }
  void load(const nlohmann::json& p, const EpochSet& layout, const std::string& pf) override {
    using namespace fields;
    band_ = bandFromJson(at(p, "band_hz", pf), pf + ".band_hz", layout.fs);
    sos_ = bandPass(layout.fs, band_.first, band_.second);
    const auto nc = static_cast<long>(layout.channels.size());
    order_ = 1;
    lag_ = 1;
    if (augmented_) {
      const auto& em = at(p, "embedding", pf);
      const std::string ef = join(pf, "embedding");
      order_ = integer(at(em, "order", ef), ef + ".order", 1, static_cast<int>(std::max<long>(1, kMaxDimension / nc)));
      lag_ = integer(at(em, "lag_samples", ef), ef + ".lag_samples", 1, 1000);
      if (static_cast<double>((order_ - 1) * lag_) > layout.margin_s * layout.fs)
        fail(ef + ".lag_samples", "the delays reach back further than the epoch's margin");
    }
    const long d = nc * order_;
    whiten_ = matrix(at(p, "reference_whitening", pf), pf + ".reference_whitening", d, d);
    const auto& l = at(p, "logistic", pf);
    const std::string lf = join(pf, "logistic");
    lr_.w = vector(at(l, "w", lf), lf + ".w", static_cast<std::size_t>(tangentSize(d)));
    lr_.b = finite(at(l, "b", lf), lf + ".b", -1e12, 1e12);
    phase_ = phaseFromJson(p, pf, layout, sos_);
  }

 private:
  static constexpr long kMaxDimension = 64;  // order x channels: the embedding's covariances stay small
  MatrixXd embeddedCovariance(const EpochSet& e, std::size_t t) const {
    return cached(cache_, e, t, embeddingKey(), [&] { return oasCovariance(embedded(e, t)); });
  }
  MeanAndLogs foldMean(const EpochSet& e, const std::vector<std::size_t>& use,
                       const std::vector<MatrixXd>& covs) const {
    return meanFromSession(
        cache_, e, embeddingKey(), [&](std::size_t t) { return embeddedCovariance(e, t); }, use, covs);
  }
  std::string embeddingKey() const {
    return bandKey("oas", band_, phase_) + " order " + std::to_string(order_) + " lag " + std::to_string(lag_);
  }
  // The band-passed window, with its delayed copies.
  MatrixXd embedded(const EpochSet& e, std::size_t t) const {
    const auto off = e.windowOffset(), len = e.windowSamples();
    const auto reach = static_cast<std::size_t>((order_ - 1) * lag_);
    const MatrixXd w = bandWindow(e.data[t], off - reach, len + reach, sos_, phase_);
    if (order_ == 1) return w;
    const Eigen::Index nc = w.rows(), n = static_cast<Eigen::Index>(len);
    MatrixXd x(nc * order_, n);
    for (int k = 0; k < order_; ++k)
      x.middleRows(k * nc, nc) = w.middleCols(static_cast<Eigen::Index>(reach) - k * lag_, n);
    return x;
  }
  void fitWith(const EpochSet& e, const std::vector<std::size_t>& use, int b) {
    std::vector<MatrixXd> covs;
    for (auto t : use) covs.push_back(embeddedCovariance(e, t));
    // the training trials' tangent vectors are the mean's last logs
    const MeanAndLogs m = foldMean(e, use, covs);
    whiten_ = m.whiten;
    MatrixXd X(static_cast<Eigen::Index>(covs.size()), tangentSize(whiten_.rows()));
    for (std::size_t i = 0; i < covs.size(); ++i)
      X.row(static_cast<Eigen::Index>(i)) = upperVector(m.logs[i]).transpose();
    lr_ = fitLogistic(X, pairLabels(e, use, b), options_);
  }
  // Order and lag by 3-fold CV inside the training trials (the outer folds never see them).
  void chooseEmbedding(const EpochSet& e, const std::vector<std::size_t>& use, int b) {
    const long nc = static_cast<long>(e.channels.size());
    const int max_order = static_cast<int>(std::max<long>(1, kMaxDimension / nc));
    const double margin = e.margin_s * e.fs;
    std::vector<int> y;
    for (auto t : use) y.push_back(e.label[t] == b ? 1 : 0);
    const auto folds = stratifiedFolds(y, 3, std::nullopt);  // GridSearchCV's StratifiedKFold(3)
    double best = -1;
    int best_order = 1, best_lag = 1;
    for (const int order : {1, 2, 3, 4, 6, 8}) {
      if (order > max_order) break;
      for (const int lag : {1, 2, 4, 8}) {
        if (order == 1 && lag > 1) break;
        if ((order - 1) * lag > margin) continue;
        order_ = order;
        lag_ = lag;
        int correct = 0, n = 0;
        for (std::size_t k = 0; k < folds.size(); ++k) {
          std::vector<std::size_t> inner;
          for (std::size_t j = 0; j < folds.size(); ++j)
            if (j != k)
              for (auto i : folds[j]) inner.push_back(use[i]);
          fitWith(e, inner, b);
          for (auto i : folds[k]) {
            correct += (decision(featureVectors(e, use[i])[0]) > 0) == (y[i] == 1);
            ++n;
          }
        }
        const double acc = n ? static_cast<double>(correct) / n : 0;
        if (acc > best + 1e-12) best = acc, best_order = order, best_lag = lag;
      }
    }
    order_ = best_order;
    lag_ = best_lag;
  }
  LogisticOptions options_;
  Phase phase_;
  std::shared_ptr<TrialCache> cache_;
  bool augmented_ = false;
  int fixed_order_ = 0, fixed_lag_ = 0;
  int order_ = 1, lag_ = 1;
  std::pair<double, double> band_ = kBand;
  dsp::Sos sos_;
  MatrixXd whiten_;
  Logistic lr_;
};

class MdmPipeline final : public PairPipeline {
 public:
  MdmPipeline(Phase phase, std::shared_ptr<TrialCache> cache) : phase_(phase), cache_(std::move(cache)) {}
  void fit(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b) override {
    sos_ = bandPass(e.fs, band_.first, band_.second);
    for (int k = 0; k < 2; ++k) {
      std::vector<MatrixXd> covs;
      std::vector<std::size_t> use;
      for (auto t : pairTrials(e, train, a, b))
        if (e.label[t] == (k == 0 ? a : b)) {
          use.push_back(t);
          covs.push_back(oas(e, t));
        }
      whiten_[k] = meanFromSession(
                       cache_, e, bandKey("oas", band_, phase_), [&](std::size_t t) { return oas(e, t); }, use, covs)
                       .whiten;
    }
  }
  // the squared distances to the two class means
  std::vector<VectorXd> featureVectors(const EpochSet& e, std::size_t t) const override {
    const MatrixXd c = oas(e, t);
    VectorXd d(2);
    for (int k = 0; k < 2; ++k) d(k) = riemannDistance2(whiten_[k], c);
    return {d};
  }
  double decision(const VectorXd& f) const override { return f(0) - f(1); }
  bool readsAfterWindow() const override { return phase_ == Phase::kZeroPhase; }
  nlohmann::json toJson(const EpochSet&) const override {
    return {{"band_hz", {band_.first, band_.second}},
            {"filter", phaseJson(phase_)},
            {"covariance", "oas"},
            {"mean_whitening", {matrixJson(whiten_[0]), matrixJson(whiten_[1])}}};
  }
  void load(const nlohmann::json& p, const EpochSet& layout, const std::string& pf) override {
    using namespace fields;
    band_ = bandFromJson(at(p, "band_hz", pf), pf + ".band_hz", layout.fs);
    sos_ = bandPass(layout.fs, band_.first, band_.second);
    const auto nc = static_cast<long>(layout.channels.size());
    const auto& m = array(at(p, "mean_whitening", pf), pf + ".mean_whitening", 2, 2);
    for (std::size_t k = 0; k < 2; ++k) whiten_[k] = matrix(m[k], item(pf + ".mean_whitening", k), nc, nc);
    phase_ = phaseFromJson(p, pf, layout, sos_);
  }

 private:
  MatrixXd oas(const EpochSet& e, std::size_t t) const {
    return cached(cache_, e, t, bandKey("oas", band_, phase_),
                  [&] { return oasCovariance(bandWindow(e, t, sos_, phase_)); });
  }
  Phase phase_;
  std::shared_ptr<TrialCache> cache_;
  std::pair<double, double> band_ = kBand;
  dsp::Sos sos_;
  MatrixXd whiten_[2];
};

}  // namespace

std::unique_ptr<PairPipeline> makeRiemannPipeline(Phase phase, std::shared_ptr<TrialCache> cache) {
  return std::make_unique<RiemannPipeline>(phase, std::move(cache));
}
std::unique_ptr<PairPipeline> makeTangentSpacePipeline(Phase phase, std::shared_ptr<TrialCache> cache, bool elastic_net,
                                                       bool augmented, int order, int lag) {
  return std::make_unique<TangentSpacePipeline>(phase, std::move(cache), elastic_net, augmented, order, lag);
}
std::unique_ptr<PairPipeline> makeMdmPipeline(Phase phase, std::shared_ptr<TrialCache> cache) {
  return std::make_unique<MdmPipeline>(phase, std::move(cache));
}

}  // namespace sabci::decode::parts
