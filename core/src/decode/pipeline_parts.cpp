#include "pipeline_parts.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "model_fields.hpp"
#include "sabci/linalg/spd.hpp"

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

MatrixXd bandWindow(const MatrixXd& x, std::size_t off, std::size_t len, const std::vector<dsp::Sos>& per_row,
                    Phase phase) {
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
  VectorXd d;
  MatrixXd u;
  linalg::eigenSymmetric(m, d, u);
  for (Eigen::Index i = 0; i < d.size(); ++i) d(i) = f(std::max(d(i), 1e-12));
  return linalg::fromEigen(u, d);
}

MatrixXd symmetricExp(const MatrixXd& m) {
  VectorXd d;
  MatrixXd u;
  linalg::eigenSymmetric(m, d, u);
  for (Eigen::Index i = 0; i < d.size(); ++i) d(i) = std::exp(d(i));
  return linalg::fromEigen(u, d);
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
  VectorXd d;
  MatrixXd u;
  linalg::eigenSymmetric(m, d, u);
  d = d.cwiseMax(1e-12).cwiseSqrt();
  half = linalg::fromEigen(u, d);
  whiten = linalg::fromEigen(u, d.cwiseInverse());
}
}  // namespace

MatrixXd riemannianMean(const std::vector<MatrixXd>& c, const MatrixXd& start, double tolerance, int max_iterations) {
  MatrixXd m = start, half, whiten, y;
  for (int it = 0; it < max_iterations; ++it) {
    halfAndWhiten(m, half, whiten);
    MatrixXd j = MatrixXd::Zero(m.rows(), m.cols());
    for (const auto& x : c) {
      linalg::congruence(whiten, x, y);
      j += spdFunction(y, logOf);
    }
    j /= static_cast<double>(c.size());
    m = half * symmetricExp(j) * half;
    m = MatrixXd((m + m.transpose()) / 2);  // evaluated first: m on both sides would alias
    if (j.norm() < tolerance) break;
  }
  return m;
}

namespace {
// The eigendecomposition of one whitened C, W C W = U diag(w) Uᵀ, and its log: where a round of
// the mean's iteration linearises from.
struct Basis {
  MatrixXd u, log;
  VectorXd w;
  MatrixXd f;  // log's divided differences at w, found when first linearised from
};
// log(W C W) as the decomposition `b` of it gives it, and that decomposition
MatrixXd exactLog(const MatrixXd& whiten, const MatrixXd& c, Basis& b) {
  MatrixXd y;
  linalg::congruence(whiten, c, y);
  linalg::eigenSymmetric(y, b.w, b.u);
  VectorXd l = b.w;
  for (Eigen::Index i = 0; i < l.size(); ++i) l(i) = std::log(std::max(l(i), 1e-12));
  b.log = linalg::fromEigen(b.u, l);
  b.f.resize(0, 0);
  return b.log;
}
// log(W' C W') to first order from the basis b of A = W C W, W' = W + ΔW and E = ΔW W^-1: A' = A +
// E A + A Eᵀ + O(ΔW²), and (Daleckii and Krein 1965) log(A + P) = log A + U (F ∘ (Uᵀ P U)) Uᵀ +
// O(P²), F the divided differences of log at the eigenvalues w (F_kk = 1/w_k); Uᵀ P U = Ẽ D + D Ẽᵀ
// for Ẽ = Uᵀ E U. Four products of n x n matrices in place of a decomposition.
MatrixXd linearisedLog(Basis& b, const MatrixXd& e) {
  const Eigen::Index n = b.w.size();
  if (b.f.size() == 0) {
    b.f.resize(n, n);
    const VectorXd w = b.w.cwiseMax(1e-12), lw = w.array().log().matrix();
    for (Eigen::Index k = 0; k < n; ++k)
      for (Eigen::Index i = 0; i < n; ++i) {
        const double r = (w(i) - w(k)) / w(k);  // log1p where the logs' difference would cancel
        b.f(i, k) = std::abs(r) > 1e-2   ? (lw(i) - lw(k)) / (w(i) - w(k))
                    : std::abs(r) < 1e-8 ? (1 - r / 2) / w(k)
                                         : std::log1p(r) / (w(i) - w(k));
      }
  }
  const MatrixXd et = linalg::inBasis(b.u, e);
  MatrixXd q(n, n);
  for (Eigen::Index k = 0; k < n; ++k)
    for (Eigen::Index i = 0; i < n; ++i) q(i, k) = b.f(i, k) * (et(i, k) * b.w(k) + b.w(i) * et(k, i));
  MatrixXd l = b.log + linalg::fromBasis(b.u, q);
  return (l + l.transpose()) / 2;
}
// exp of a symmetric matrix: its Taylor series where ‖J‖ <= 0.1 (terms until one is below 1e-17
// of the identity's norm), else by decomposition
MatrixXd nearZeroExp(const MatrixXd& j) {
  const double norm = j.norm();
  if (norm > 0.1) return symmetricExp(j);
  const Eigen::Index n = j.rows();
  MatrixXd sum = MatrixXd::Identity(n, n), term = sum;
  for (int k = 1; k <= 20 && term.norm() > 1e-17 * std::sqrt(static_cast<double>(n)); ++k) {
    term = linalg::product(term, j) / k;
    sum += term;
  }
  return (sum + sum.transpose()) / 2;
}
}  // namespace

MeanAndLogs riemannianMeanAndLogs(const std::vector<MatrixXd>& c, const MatrixXd& start, double tolerance,
                                  int max_iterations, const std::vector<MatrixXd>* logs_at_start) {
  // The fixed-point iteration M <- M^½ exp(J) M^½, J the mean of log(M^-½ C M^-½), converges
  // linearly (each step shrinks ‖J‖ about 6-fold on 64-channel EEG). Two things make it cheap:
  // - Anderson acceleration (Walker and Ni 2011; depth kDepth, restarted when ‖J‖ grows) in the
  //   linear chart y = M0^-½ M M0^-½ - I at the start M0: a step 20-30-fold, each round costing
  //   two decompositions (M^½ and exp J) besides the logs.
  // - The logs of a round close to the last round that decomposed every C are that round's
  //   linearised (linearisedLog: four products, not a decomposition). Its error is about
  //   0.1 ‖E‖² (measured on EEGMMIDB and in tests/decode), ‖E‖ the relative change of M^-½
  //   since; a round linearises when ‖E‖² <= 4 x tolerance, so the logs' error stays under
  //   half the tolerance, the order of the mean's own (the iteration stops anywhere within
  //   it). On 64-channel EEG a cross-validation fold's mean decomposes every C in two rounds
  //   of six (the first is the session mean's, cached), a class's mean (mdm) in two of six.
  // - Near the mean, exp J of the plain step is its Taylor series (‖J‖ <= 0.1: to 1e-16 in
  //   at most 10 products), not a decomposition.
  constexpr std::size_t kDepth = 4;
  MeanAndLogs r;
  r.mean = start;
  r.logs.resize(c.size());
  const Eigen::Index n = start.rows();
  const MatrixXd eye = MatrixXd::Identity(n, n);
  MatrixXd h0, w0, half, y_plain;
  halfAndWhiten(start, h0, w0);
  std::vector<Basis> basis(c.size());
  bool have_basis = false;
  MatrixXd basis_whiten, basis_half;
  MatrixXd y = MatrixXd::Zero(n, n), y_prev, f_prev;
  std::vector<VectorXd> dy, df;  // the last differences of the iterates and of their residuals
  double last = std::numeric_limits<double>::infinity();
  for (r.iterations = 1;; ++r.iterations) {
    if (r.iterations == 1) {
      half = h0;
      r.whiten = w0;
    } else {
      halfAndWhiten(r.mean, half, r.whiten);
    }
    MatrixXd e;
    bool linear = false;
    if (have_basis) {
      e = linalg::product(r.whiten - basis_whiten, basis_half);
      linear = e.squaredNorm() <= 4 * tolerance;
    }
    MatrixXd j = MatrixXd::Zero(n, n);
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (r.iterations == 1 && logs_at_start)
        r.logs[i] = (*logs_at_start)[i];
      else
        r.logs[i] = linear ? linearisedLog(basis[i], e) : exactLog(r.whiten, c[i], basis[i]);
      j += r.logs[i];
    }
    if (!linear && !(r.iterations == 1 && logs_at_start)) {
      ++r.decomposed;
      have_basis = true;
      basis_whiten = r.whiten;
      basis_half = half;
    }
    j /= static_cast<double>(c.size());
    const double norm = j.norm();
    if (norm < tolerance || r.iterations >= max_iterations) break;
    if (norm > last) dy.clear(), df.clear();  // the accelerated step overshot: restart from here
    last = norm;
    linalg::congruence(half, nearZeroExp(j), y_plain);  // the plain step's M, in the chart
    const MatrixXd g = linalg::congruence(w0, y_plain) - eye;
    const MatrixXd f = g - y;
    if (r.iterations > 1) {
      dy.emplace_back(Eigen::Map<const VectorXd>(MatrixXd(y - y_prev).data(), n * n));
      df.emplace_back(Eigen::Map<const VectorXd>(MatrixXd(f - f_prev).data(), n * n));
      if (dy.size() > kDepth) dy.erase(dy.begin()), df.erase(df.begin());
    }
    y_prev = y;
    f_prev = f;
    MatrixXd next = g;
    if (!dy.empty()) {  // y + f - (ΔY + ΔF) γ, γ the least-squares fit of f by ΔF
      MatrixXd DF(n * n, static_cast<Eigen::Index>(df.size()));
      for (std::size_t k = 0; k < df.size(); ++k) DF.col(static_cast<Eigen::Index>(k)) = df[k];
      const VectorXd gamma = DF.colPivHouseholderQr().solve(Eigen::Map<const VectorXd>(f.data(), n * n));
      VectorXd step = Eigen::Map<const VectorXd>(f.data(), n * n);
      for (std::size_t k = 0; k < df.size(); ++k) step -= gamma(static_cast<Eigen::Index>(k)) * (dy[k] + df[k]);
      next = y + Eigen::Map<const MatrixXd>(step.data(), n, n);
      next = MatrixXd((next + next.transpose()) / 2);
      // an extrapolation out of the cone (I + y not positive definite): the plain step instead
      if (Eigen::LLT<MatrixXd>(eye + next).info() != Eigen::Success) next = g, dy.clear(), df.clear();
    }
    y = next;
    linalg::congruence(h0, eye + y, r.mean);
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
  MatrixXd y;
  linalg::congruence(whiten, c, y);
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
  MatrixXd y;
  linalg::congruence(whiten, c, y);
  const VectorXd values = linalg::eigenvaluesSymmetric(y);
  double d = 0;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double l = std::log(std::max(values(i), 1e-12));
    d += l * l;
  }
  return d;
}

}  // namespace sabci::decode::parts
