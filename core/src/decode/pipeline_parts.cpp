#include "pipeline_parts.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "model_fields.hpp"

namespace sabci::decode {

Eigen::MatrixXd TrialCache::get(const EpochSet& e, std::size_t trial, const std::string& key,
                                const std::function<Eigen::MatrixXd()>& compute) {
  if (&e != epochs_) return compute();
  auto k = std::make_pair(trial, key);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = values_.find(k); it != values_.end()) return it->second;
  }
  // computed unlocked (a computation may ask the cache for what it is made of); two folds asking
  // at once compute the same value, and the first one stored is kept
  Eigen::MatrixXd v = compute();
  const std::lock_guard<std::mutex> lock(mutex_);
  return values_.emplace(std::move(k), std::move(v)).first->second;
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
double logOf(double x) { return std::log(x); }
}  // namespace

MatrixXd riemannianMean(const std::vector<MatrixXd>& c, int max_iterations) {
  MatrixXd m = MatrixXd::Zero(c[0].rows(), c[0].cols());
  for (const auto& x : c) m += x;
  m /= static_cast<double>(c.size());
  return riemannianMean(c, m, 1e-9, max_iterations);
}

namespace {
// M^½ and M^-½ from one decomposition of M
void halfAndWhiten(const MatrixXd& m, MatrixXd& half, MatrixXd& whiten) {
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(m);
  VectorXd d = es.eigenvalues().cwiseMax(1e-12).cwiseSqrt();
  half.noalias() = es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
  d = d.cwiseInverse();
  whiten.noalias() = es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
}
// W C W, W symmetric, into `out` (`tmp` a buffer)
void congruence(const MatrixXd& w, const MatrixXd& c, MatrixXd& tmp, MatrixXd& out) {
  tmp.noalias() = w * c;
  out.noalias() = tmp * w;
}
}  // namespace

MatrixXd riemannianMean(const std::vector<MatrixXd>& c, const MatrixXd& start, double tolerance, int max_iterations) {
  MatrixXd m = start, half, whiten, tmp, y;
  for (int it = 0; it < max_iterations; ++it) {
    halfAndWhiten(m, half, whiten);
    MatrixXd j = MatrixXd::Zero(m.rows(), m.cols());
    for (const auto& x : c) {
      congruence(whiten, x, tmp, y);
      j += spdFunction(y, logOf);
    }
    j /= static_cast<double>(c.size());
    m = half * symmetricExp(j) * half;
    m = (m + m.transpose()) / 2;
    if (j.norm() < tolerance) break;
  }
  return m;
}

MeanAndLogs riemannianMeanAndLogs(const std::vector<MatrixXd>& c, const MatrixXd& start, double tolerance, int max_iterations,
                                  const std::vector<MatrixXd>* logs_at_start) {
  // The fixed-point iteration M <- M^½ exp(J) M^½ converges linearly (each step shrinks ‖J‖ about
  // 6-fold on 64-channel EEG); Anderson acceleration (Walker and Ni 2011; depth kDepth, restarted
  // when ‖J‖ grows) of it in the chart x = log(M0^-½ M M0^-½) at the start M0 needs half the
  // iterations to the same tolerance, each costing two decompositions more than the n of the C.
  constexpr std::size_t kDepth = 4;
  MeanAndLogs r;
  r.mean = start;
  r.logs.resize(c.size());
  const Eigen::Index n = start.rows();
  MatrixXd h0, w0, half, tmp, y;
  halfAndWhiten(start, h0, w0);
  MatrixXd x = MatrixXd::Zero(n, n), x_prev, f_prev;
  std::vector<VectorXd> dx, df;  // the last differences of the iterates and of their residuals
  double last = std::numeric_limits<double>::infinity();
  for (r.iterations = 1;; ++r.iterations) {
    MatrixXd j = MatrixXd::Zero(n, n);
    if (r.iterations == 1) {
      half = h0;
      r.whiten = w0;
    } else {
      halfAndWhiten(r.mean, half, r.whiten);
    }
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (r.iterations == 1 && logs_at_start) {
        r.logs[i] = (*logs_at_start)[i];
      } else {
        congruence(r.whiten, c[i], tmp, y);
        r.logs[i] = spdFunction(y, logOf);
      }
      j += r.logs[i];
    }
    j /= static_cast<double>(c.size());
    const double norm = j.norm();
    if (norm < tolerance || r.iterations >= max_iterations) break;
    if (norm > last) dx.clear(), df.clear();  // the accelerated step overshot: restart from here
    last = norm;
    congruence(half, symmetricExp(j), tmp, y);  // the plain step's M, in the chart
    congruence(w0, y, tmp, half);
    const MatrixXd g = spdFunction((half + half.transpose()) / 2, logOf);
    const MatrixXd f = g - x;
    if (r.iterations > 1) {
      dx.emplace_back(Eigen::Map<const VectorXd>(MatrixXd(x - x_prev).data(), n * n));
      df.emplace_back(Eigen::Map<const VectorXd>(MatrixXd(f - f_prev).data(), n * n));
      if (dx.size() > kDepth) dx.erase(dx.begin()), df.erase(df.begin());
    }
    x_prev = x;
    f_prev = f;
    if (dx.empty()) {
      x = g;
    } else {  // x + f - (ΔX + ΔF) γ, γ the least-squares fit of f by ΔF
      MatrixXd DF(n * n, static_cast<Eigen::Index>(df.size()));
      for (std::size_t k = 0; k < df.size(); ++k) DF.col(static_cast<Eigen::Index>(k)) = df[k];
      const VectorXd gamma = DF.colPivHouseholderQr().solve(Eigen::Map<const VectorXd>(f.data(), n * n));
      VectorXd step = Eigen::Map<const VectorXd>(f.data(), n * n);
      for (std::size_t k = 0; k < df.size(); ++k) step -= gamma(static_cast<Eigen::Index>(k)) * (dx[k] + df[k]);
      x += Eigen::Map<const MatrixXd>(step.data(), n, n);
      x = (x + x.transpose()) / 2;
    }
    congruence(h0, symmetricExp(x), tmp, r.mean);
    r.mean = (r.mean + r.mean.transpose()) / 2;
  }
  return r;
}

MatrixXd logEuclideanMean(const std::vector<MatrixXd>& logs) {
  MatrixXd s = MatrixXd::Zero(logs[0].rows(), logs[0].cols());
  for (const auto& l : logs) s += l;
  return symmetricExp(s / static_cast<double>(logs.size()));
}

Eigen::Index tangentSize(Eigen::Index n) { return n * (n + 1) / 2; }

VectorXd tangentVector(const MatrixXd& whiten, const MatrixXd& c) {
  MatrixXd tmp, y;
  congruence(whiten, c, tmp, y);
  return upperVector(spdFunction(y, logOf));
}

VectorXd upperVector(const MatrixXd& s) {
  VectorXd v(tangentSize(s.rows()));
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < s.rows(); ++i)
    for (Eigen::Index j = i; j < s.cols(); ++j) v(k++) = (i == j ? 1.0 : std::sqrt(2.0)) * s(i, j);
  return v;
}

double riemannDistance2(const MatrixXd& whiten, const MatrixXd& c) {
  MatrixXd tmp, y;
  congruence(whiten, c, tmp, y);
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(y, Eigen::EigenvaluesOnly);
  double d = 0;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const double l = std::log(std::max(es.eigenvalues()(i), 1e-12));
    d += l * l;
  }
  return d;
}

}  // namespace sabci::decode::parts
