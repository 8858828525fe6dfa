// The pipelines on covariance matrices of the 8-30 Hz band-passed window (Barachant et al. 2012;
// MOABB's Riemannian pipelines):
//   riemann: sample covariance (+1e-6 trace/n I), tangent space at the log-Euclidean mean,
//            shrinkage LDA;
//   ts-lr:   OAS covariance, tangent space at the affine-invariant (Riemannian) mean, logistic
//            regression with C = 1 (L2; MOABB's TS+LR);
//   ts-en:   the same with the elastic net, l1_ratio 0.15, C = 1;
//   mdm:     OAS covariance, minimum distance to each class's Riemannian mean (the decision:
//            δ²(C, M_a) - δ²(C, M_b), > 0 nearer b).
#include <Eigen/Eigenvalues>
#include <cmath>

#include "model_fields.hpp"
#include "pipeline_parts.hpp"
#include "sabci/decode/logistic.hpp"

namespace sabci::decode::parts {

namespace {

double logOf(double x) { return std::log(x); }
double invSqrtOf(double x) { return 1.0 / std::sqrt(x); }

constexpr std::pair<double, double> kBand{8.0, 30.0};

class RiemannPipeline final : public PairPipeline {
 public:
  void fit(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b) override {
    sos_ = bandPass(e.fs, band_.first, band_.second);
    const auto use = pairTrials(e, train, a, b);
    std::vector<MatrixXd> covs;
    for (auto t : use) covs.push_back(cov(e, t));
    // the log-Euclidean mean as the reference point
    MatrixXd logsum = MatrixXd::Zero(covs[0].rows(), covs[0].cols());
    for (const auto& c : covs) logsum += spdFunction(c, logOf);
    const MatrixXd ref = symmetricExp(logsum / static_cast<double>(covs.size()));
    whiten_ = spdFunction(ref, invSqrtOf);
    MatrixXd X(static_cast<Eigen::Index>(covs.size()), tangentSize(ref.rows()));
    for (std::size_t i = 0; i < covs.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = tangentVector(whiten_, covs[i]).transpose();
    lda_ = fitLda(X, pairLabels(e, use, b), true);
  }
  std::vector<VectorXd> featureVectors(const EpochSet& e, std::size_t t) const override {
    return {tangentVector(whiten_, cov(e, t))};
  }
  double decision(const VectorXd& f) const override { return lda_.decision(f); }
  nlohmann::json toJson(const EpochSet&) const override {
    return {{"band_hz", {band_.first, band_.second}}, {"reference_whitening", matrixJson(whiten_)}, {"lda", ldaJson(lda_)}};
  }
  void load(const nlohmann::json& p, const EpochSet& layout, const std::string& pf) override {
    using namespace fields;
    band_ = bandFromJson(at(p, "band_hz", pf), pf + ".band_hz", layout.fs);
    sos_ = bandPass(layout.fs, band_.first, band_.second);
    const auto nc = static_cast<long>(layout.channels.size());
    whiten_ = matrix(at(p, "reference_whitening", pf), pf + ".reference_whitening", nc, nc);
    lda_ = ldaFromJson(p, pf, static_cast<std::size_t>(tangentSize(nc)));
  }

 private:
  MatrixXd cov(const EpochSet& e, std::size_t t) const {
    MatrixXd c = covariance(bandWindow(e, t, sos_));
    c += 1e-6 * c.trace() / static_cast<double>(c.rows()) * MatrixXd::Identity(c.rows(), c.cols());
    return c;
  }
  std::pair<double, double> band_ = kBand;
  dsp::Sos sos_;
  MatrixXd whiten_;
  Lda lda_;
};

class TangentSpacePipeline final : public PairPipeline {
 public:
  explicit TangentSpacePipeline(bool elastic_net) { options_.l1_ratio = elastic_net ? 0.15 : 0.0; }
  void fit(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b) override {
    sos_ = bandPass(e.fs, band_.first, band_.second);
    const auto use = pairTrials(e, train, a, b);
    std::vector<MatrixXd> covs;
    for (auto t : use) covs.push_back(oasCovariance(bandWindow(e, t, sos_)));
    whiten_ = spdFunction(riemannianMean(covs), invSqrtOf);
    MatrixXd X(static_cast<Eigen::Index>(covs.size()), tangentSize(whiten_.rows()));
    for (std::size_t i = 0; i < covs.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = tangentVector(whiten_, covs[i]).transpose();
    lr_ = fitLogistic(X, pairLabels(e, use, b), options_);
  }
  std::vector<VectorXd> featureVectors(const EpochSet& e, std::size_t t) const override {
    return {tangentVector(whiten_, oasCovariance(bandWindow(e, t, sos_)))};
  }
  double decision(const VectorXd& f) const override { return lr_.decision(f); }
  nlohmann::json toJson(const EpochSet&) const override {
    return {{"band_hz", {band_.first, band_.second}},
            {"covariance", "oas"},
            {"reference", "riemannian mean"},
            {"reference_whitening", matrixJson(whiten_)},
            {"logistic", {{"w", std::vector<double>(lr_.w.data(), lr_.w.data() + lr_.w.size())},
                          {"b", lr_.b},
                          {"c", options_.c},
                          {"l1_ratio", options_.l1_ratio}}}};
  }
  void load(const nlohmann::json& p, const EpochSet& layout, const std::string& pf) override {
    using namespace fields;
    band_ = bandFromJson(at(p, "band_hz", pf), pf + ".band_hz", layout.fs);
    sos_ = bandPass(layout.fs, band_.first, band_.second);
    const auto nc = static_cast<long>(layout.channels.size());
    whiten_ = matrix(at(p, "reference_whitening", pf), pf + ".reference_whitening", nc, nc);
    const auto& l = at(p, "logistic", pf);
    const std::string lf = join(pf, "logistic");
    lr_.w = vector(at(l, "w", lf), lf + ".w", static_cast<std::size_t>(tangentSize(nc)));
    lr_.b = finite(at(l, "b", lf), lf + ".b", -1e12, 1e12);
  }

 private:
  LogisticOptions options_;
  std::pair<double, double> band_ = kBand;
  dsp::Sos sos_;
  MatrixXd whiten_;
  Logistic lr_;
};

class MdmPipeline final : public PairPipeline {
 public:
  void fit(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b) override {
    sos_ = bandPass(e.fs, band_.first, band_.second);
    for (int k = 0; k < 2; ++k) {
      std::vector<MatrixXd> covs;
      for (auto t : pairTrials(e, train, a, b))
        if (e.label[t] == (k == 0 ? a : b)) covs.push_back(oasCovariance(bandWindow(e, t, sos_)));
      whiten_[k] = spdFunction(riemannianMean(covs), invSqrtOf);
    }
  }
  // the squared distances to the two class means
  std::vector<VectorXd> featureVectors(const EpochSet& e, std::size_t t) const override {
    const MatrixXd c = oasCovariance(bandWindow(e, t, sos_));
    VectorXd d(2);
    for (int k = 0; k < 2; ++k) d(k) = riemannDistance2(whiten_[k], c);
    return {d};
  }
  double decision(const VectorXd& f) const override { return f(0) - f(1); }
  nlohmann::json toJson(const EpochSet&) const override {
    return {{"band_hz", {band_.first, band_.second}},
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
  }

 private:
  std::pair<double, double> band_ = kBand;
  dsp::Sos sos_;
  MatrixXd whiten_[2];
};

}  // namespace

std::unique_ptr<PairPipeline> makeRiemannPipeline() { return std::make_unique<RiemannPipeline>(); }
std::unique_ptr<PairPipeline> makeTangentSpacePipeline(bool elastic_net) {
  return std::make_unique<TangentSpacePipeline>(elastic_net);
}
std::unique_ptr<PairPipeline> makeMdmPipeline() { return std::make_unique<MdmPipeline>(); }

}  // namespace sabci::decode::parts
