#include "pipeline_parts.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "model_fields.hpp"

namespace sabci::decode {

Eigen::MatrixXd TrialCache::get(const EpochSet& e, std::size_t trial, const std::string& key,
                                const std::function<Eigen::MatrixXd()>& compute) {
  if (&e != epochs_) return compute();
  const auto k = std::make_pair(trial, key);
  auto it = values_.find(k);
  if (it == values_.end()) it = values_.emplace(k, compute()).first;
  return it->second;
}

}  // namespace sabci::decode

namespace sabci::decode::parts {

std::vector<int> pairLabels(const EpochSet& e, const std::vector<std::size_t>& t, int b) {
  std::vector<int> y;
  for (auto i : t) y.push_back(e.label[i] == b ? 1 : 0);
  return y;
}

MatrixXd bandWindow(const EpochSet& e, std::size_t trial, const dsp::Sos& sos, Phase phase) {
  return bandWindow(e.data[trial], e.windowOffset(), e.windowSamples(), sos, phase);
}

MatrixXd bandWindow(const MatrixXd& x, std::size_t off, std::size_t len, const dsp::Sos& sos, Phase phase) {
  const auto nc = static_cast<std::size_t>(x.rows()), ns = static_cast<std::size_t>(x.cols());
  MatrixXd buf = x;  // column-major: sample-major, the channels of a sample side by side
  if (phase == Phase::kZeroPhase) {
    dsp::filtfilt(sos, buf.data(), ns, nc, off);  // only the window is kept
  } else {
    dsp::SosFilter f(sos, nc);
    f.process(buf.data(), ns);
  }
  return buf.middleCols(static_cast<Eigen::Index>(off), static_cast<Eigen::Index>(len));
}

MatrixXd bandWindow(const MatrixXd& x, std::size_t off, std::size_t len, const std::vector<dsp::Sos>& per_row, Phase phase) {
  MatrixXd buf = x;  // sample-major, as above
  const auto ns = static_cast<std::size_t>(x.cols());
  if (phase == Phase::kZeroPhase) {
    dsp::filtfilt(per_row, buf.data(), ns, off);
  } else {
    dsp::SosFilter f(per_row);
    f.process(buf.data(), ns);
  }
  return buf.middleCols(static_cast<Eigen::Index>(off), static_cast<Eigen::Index>(len));
}

MatrixXd cached(const std::shared_ptr<TrialCache>& cache, const EpochSet& e, std::size_t trial, const std::string& key,
                const std::function<MatrixXd()>& compute) {
  return cache ? cache->get(e, trial, key, compute) : compute();
}

std::string bandKey(const char* what, std::pair<double, double> band, Phase phase) {
  return std::string(what) + " " + std::to_string(band.first) + "-" + std::to_string(band.second) +
         (phase == Phase::kZeroPhase ? " zero-phase" : " causal");
}

nlohmann::json phaseJson(Phase p) { return p == Phase::kZeroPhase ? "zero-phase" : "causal"; }

Phase phaseFromJson(const nlohmann::json& pair, const std::string& field, const EpochSet& layout, const dsp::Sos& sos) {
  if (!pair.contains("filter")) return Phase::kCausal;
  const std::string f = fields::join(field, "filter");
  const std::string v = fields::text(pair.at("filter"), f);
  if (v == "causal") return Phase::kCausal;
  if (v != "zero-phase") fields::fail(f, "expected causal or zero-phase");
  if (layout.epochSamples() <= static_cast<std::int64_t>(dsp::filtfiltPadding(sos)))
    fields::fail(f, "the epoch is too short for zero-phase filtering");
  return Phase::kZeroPhase;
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

// An "lda" entry of n weights (issue 16: every field checked).
Lda ldaFromJson(const nlohmann::json& pair, const std::string& field, std::size_t n) {
  const auto& l = fields::at(pair, "lda", field);
  const std::string lf = fields::join(field, "lda");
  Lda lda;
  lda.w = fields::vector(fields::at(l, "w", lf), lf + ".w", n);
  lda.b = fields::finite(fields::at(l, "b", lf), lf + ".b", -1e12, 1e12);
  if (l.contains("shrinkage")) lda.shrinkage = fields::finite(l.at("shrinkage"), lf + ".shrinkage", 0, 1);
  return lda;
}
// A band [low, high] Hz a 4th-order Butterworth band-pass can be designed for at fs.
std::pair<double, double> bandFromJson(const nlohmann::json& j, const std::string& field, double fs) {
  const auto& band = fields::array(j, field, 2, 2);
  const double lo = fields::finite(band[0], field, 0, fs / 2), hi = fields::finite(band[1], field, 0, fs / 2);
  if (!(lo > 0 && lo < std::min(hi, 0.45 * fs)))
    fields::fail(field, "expected [low, high] Hz with 0 < low < high and low below " + std::to_string(0.45 * fs));
  return {lo, hi};
}
dsp::Sos bandPass(double fs, double lo, double hi) {
  return dsp::butterworth(4, dsp::FilterType::kBandPass, fs, lo, std::min(hi, 0.45 * fs));
}

std::vector<std::size_t> pairTrials(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b) {
  std::vector<std::size_t> use;
  for (auto t : train)
    if (e.label[t] == a || e.label[t] == b) use.push_back(t);
  return use;
}

MatrixXd oasCovariance(const MatrixXd& x) {
  const MatrixXd s = covariance(x);
  const double p = static_cast<double>(s.rows()), n = static_cast<double>(x.cols());
  const double mu = s.trace() / p;
  const double alpha = s.array().square().mean();
  const double num = alpha + mu * mu, den = (n + 1.0) * (alpha - mu * mu / p);
  const double shrink = den == 0 ? 1.0 : std::min(num / den, 1.0);
  MatrixXd c = (1.0 - shrink) * s;
  c.diagonal().array() += shrink * mu;
  return c;
}

MatrixXd spdFunction(const MatrixXd& m, double (*f)(double)) {
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(m);
  VectorXd d = es.eigenvalues();
  for (Eigen::Index i = 0; i < d.size(); ++i) d(i) = f(std::max(d(i), 1e-12));
  return es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
}

MatrixXd symmetricExp(const MatrixXd& m) {
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(m);
  VectorXd d = es.eigenvalues();
  for (Eigen::Index i = 0; i < d.size(); ++i) d(i) = std::exp(d(i));
  return es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
}

namespace {
double invSqrtOf(double x) { return 1.0 / std::sqrt(x); }
double logOf(double x) { return std::log(x); }
double sqrtOf(double x) { return std::sqrt(x); }
}  // namespace

MatrixXd riemannianMean(const std::vector<MatrixXd>& c, int max_iterations) {
  MatrixXd m = MatrixXd::Zero(c[0].rows(), c[0].cols());
  for (const auto& x : c) m += x;
  m /= static_cast<double>(c.size());
  return riemannianMean(c, m, 1e-9, max_iterations);
}

MatrixXd riemannianMean(const std::vector<MatrixXd>& c, const MatrixXd& start, double tolerance, int max_iterations) {
  MatrixXd m = start;
  for (int it = 0; it < max_iterations; ++it) {
    const MatrixXd half = spdFunction(m, sqrtOf), whiten = spdFunction(m, invSqrtOf);
    MatrixXd j = MatrixXd::Zero(m.rows(), m.cols());
    for (const auto& x : c) j += spdFunction(whiten * x * whiten, logOf);
    j /= static_cast<double>(c.size());
    m = half * symmetricExp(j) * half;
    m = (m + m.transpose()) / 2;
    if (j.norm() < tolerance) break;
  }
  return m;
}

Eigen::Index tangentSize(Eigen::Index n) { return n * (n + 1) / 2; }

VectorXd tangentVector(const MatrixXd& whiten, const MatrixXd& c) {
  const MatrixXd s = spdFunction(whiten * c * whiten, logOf);
  VectorXd v(tangentSize(s.rows()));
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < s.rows(); ++i)
    for (Eigen::Index j = i; j < s.cols(); ++j) v(k++) = (i == j ? 1.0 : std::sqrt(2.0)) * s(i, j);
  return v;
}

double riemannDistance2(const MatrixXd& whiten, const MatrixXd& c) {
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(whiten * c * whiten, Eigen::EigenvaluesOnly);
  double d = 0;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const double l = std::log(std::max(es.eigenvalues()(i), 1e-12));
    d += l * l;
  }
  return d;
}

}  // namespace sabci::decode::parts
