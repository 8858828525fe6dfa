#include "sabci/decode/recentre.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>

#include "pipeline_parts.hpp"
#include "sabci/decode/epochs.hpp"

namespace sabci::decode {
namespace {
double invSqrt(double x) { return 1.0 / std::sqrt(x); }
dsp::Sos referenceBand(const Recentring& r, double fs) { return parts::bandPass(fs, r.lo_hz, std::min(r.hi_hz, 0.45 * fs)); }
}  // namespace

void SessionReference::addRest(const Eigen::MatrixXd& cov) {
  if (!cov.allFinite()) return;
  rest_.push_back(cov);
  while (static_cast<int>(rest_.size()) > r_.rest_windows) rest_.pop_front();
}

void SessionReference::addTrial(const Eigen::MatrixXd& cov, int cls) {
  if (cls < 0 || cls > 63 || !cov.allFinite()) return;
  if (trials_.size() <= static_cast<std::size_t>(cls)) trials_.resize(static_cast<std::size_t>(cls) + 1);
  auto& q = trials_[static_cast<std::size_t>(cls)];
  q.push_back(cov);
  while (static_cast<int>(q.size()) > r_.per_class) q.pop_front();
}

void SessionReference::addLeadIn(const Eigen::MatrixXd& lead, double fs) {
  const auto len = static_cast<Eigen::Index>(std::llround(r_.rest_s * fs));
  if (len < 16) return;
  const Eigen::Index n = lead.cols() / len;
  for (Eigen::Index k = n - 1; k >= 0; --k)
    addRest(restCovariance(r_, lead, static_cast<std::size_t>(lead.cols() - k * len), fs));
}

std::size_t SessionReference::perClass() const {
  std::size_t m = static_cast<std::size_t>(-1), classes = 0;
  for (const auto& q : trials_) {
    if (q.empty()) continue;  // a class index never seen (a model's class absent so far) does not count
    ++classes;
    m = std::min(m, q.size());
  }
  // balanced only once two classes have trials: one class alone would be the imbalance itself
  return classes >= 2 ? m : 0;
}

std::size_t SessionReference::balancedTrials() const {
  std::size_t classes = 0;
  for (const auto& q : trials_) classes += q.empty() ? 0 : 1;
  return perClass() * classes;
}

std::vector<Eigen::MatrixXd> SessionReference::members() const {
  std::vector<Eigen::MatrixXd> all(rest_.begin(), rest_.end());
  const std::size_t m = perClass();
  for (const auto& q : trials_)
    if (m > 0 && !q.empty())
      for (std::size_t k = q.size() - m; k < q.size(); ++k) all.push_back(q[k]);
  return all;
}

void SessionReference::update() {
  const auto all = members();
  if (all.empty()) return;
  const bool warm = mean_.rows() == all[0].rows() && mean_.allFinite();
  mean_ = warm ? parts::riemannianMean(all, mean_, 1e-7, 2) : parts::riemannianMean(all);
  const Eigen::MatrixXd w = parts::spdFunction(mean_, invSqrt);
  if (w.allFinite()) {
    whiten_ = w;
  } else {
    mean_.resize(0, 0);
    whiten_.resize(0, 0);
  }
}

Eigen::MatrixXd SessionReference::whitener(Eigen::Index channels) const {
  if (whiten_.rows() != channels) return Eigen::MatrixXd::Identity(channels, channels);
  return whiten_;
}

Eigen::MatrixXd restCovariance(const Recentring& r, const Eigen::MatrixXd& x, std::size_t cue, double fs) {
  const auto want = static_cast<std::size_t>(std::llround(r.rest_s * fs));
  const std::size_t len = std::min({want, cue, static_cast<std::size_t>(x.cols())});
  if (len < 16) return Eigen::MatrixXd::Constant(x.rows(), x.rows(), std::nan(""));  // too little to say
  const Eigen::MatrixXd seg = x.middleCols(static_cast<Eigen::Index>(cue - len), static_cast<Eigen::Index>(len));
  return parts::oasCovariance(parts::bandWindow(seg, 0, len, referenceBand(r, fs), parts::Phase::kZeroPhase));
}

Eigen::MatrixXd restCovariance(const Recentring& r, const EpochSet& e, std::size_t t) {
  return restCovariance(r, e.data[t], static_cast<std::size_t>(std::max<std::int64_t>(e.samplesBeforeCue(), 0)), e.fs);
}

Eigen::MatrixXd windowCovariance(const Recentring& r, const EpochSet& e, std::size_t t) {
  return parts::oasCovariance(parts::bandWindow(e, t, referenceBand(r, e.fs), parts::Phase::kCausal));
}

void recentreSession(EpochSet& e, const Recentring& r, const std::vector<std::size_t>& trials) {
  std::vector<std::size_t> mine = trials;
  if (mine.empty())
    for (std::size_t t = 0; t < e.size(); ++t) mine.push_back(t);
  Recentring all = r;  // the whole session: every rest window, every trial's class in balance
  all.rest_windows = static_cast<int>(std::max<std::size_t>(mine.size(), 1));
  all.per_class = static_cast<int>(std::max<std::size_t>(mine.size(), 1));
  SessionReference whole(all);
  std::set<std::string> runs;  // the session's recordings: each one's lead-in once, before its first trial
  for (const auto t : mine) {
    if (const auto lead = e.lead_in.find(e.source[t]); runs.insert(e.source[t]).second && lead != e.lead_in.end())
      whole.addLeadIn(lead->second, e.fs);
    whole.addRest(restCovariance(r, e, t));
    whole.addTrial(windowCovariance(r, e, t), e.label[t]);
  }
  whole.update();
  const Eigen::MatrixXd w = whole.whitener(static_cast<Eigen::Index>(e.channels.size()));
  for (const auto t : mine) e.data[t] = w * e.data[t];
  for (const auto& run : runs)  // every sample the session holds, so it is centred as a whole
    if (const auto lead = e.lead_in.find(run); lead != e.lead_in.end()) lead->second = w * lead->second;
  e.recentre = r;
  e.recentre.on = true;
}

void recentreCausally(EpochSet& e, const Recentring& r, const std::vector<bool>& cued, const ArtefactGate* gate) {
  std::optional<SessionReference> ref;
  for (std::size_t t = 0; t < e.size(); ++t) {
    // each run (recording) starts its reference anew, as a run's online decoder does
    if (!ref || (t > 0 && e.source[t] != e.source[t - 1])) {
      ref.emplace(r);
      if (const auto lead = e.lead_in.find(e.source[t]); lead != e.lead_in.end()) ref->addLeadIn(lead->second, e.fs);
    }
    ref->addRest(restCovariance(r, e, t));
    ref->update();
    const Eigen::MatrixXd w = ref->whitener(static_cast<Eigen::Index>(e.channels.size()));
    const Eigen::MatrixXd cov = windowCovariance(r, e, t);  // of the samples as recorded
    e.data[t] = w * e.data[t];
    // a decided cued trial joins the balanced buffer, unless the gate rejected it (judged, as
    // online, on the re-centred epoch)
    if ((cued.empty() || (t < cued.size() && cued[t])) && !(gate && judge(*gate, e, t).rejected))
      ref->addTrial(cov, e.label[t]);
  }
  e.recentre = r;
  e.recentre.on = true;
}

namespace {
double procrustesCost(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& b, const Eigen::MatrixXd& u) {
  double f = 0;
  for (std::size_t c = 0; c < a.size(); ++c) f += (a[c] - u * b[c] * u.transpose()).squaredNorm();
  return f;
}
}  // namespace

Eigen::MatrixXd procrustesRotation(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& b,
                                   int iterations) {
  const Eigen::Index n = a.empty() ? 0 : a[0].rows();
  Eigen::MatrixXd u = Eigen::MatrixXd::Identity(n, n);
  if (a.empty() || a.size() != b.size()) return u;
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(n, n);
  double f = procrustesCost(a, b, u), step = 1.0 / std::max(1e-12, f);
  for (int it = 0; it < iterations && f > 1e-20; ++it) {
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, n);  // the Euclidean gradient
    for (std::size_t c = 0; c < a.size(); ++c) g -= 4.0 * (a[c] - u * b[c] * u.transpose()) * u * b[c];
    const Eigen::MatrixXd omega = g * u.transpose() - u * g.transpose();  // skew: the gradient on O(n)
    if (omega.norm() < 1e-14) break;
    bool moved = false;
    for (int halve = 0; halve < 40; ++halve, step /= 2) {
      const Eigen::MatrixXd w = 0.5 * step * omega;
      const Eigen::MatrixXd next = (id + w).partialPivLu().solve((id - w) * u);  // Cayley: stays orthogonal
      const double fn = procrustesCost(a, b, next);
      if (fn < f) {
        u = next;
        f = fn;
        step *= 2;
        moved = true;
        break;
      }
    }
    if (!moved) break;
  }
  return u;
}

namespace {
double dispersion(const std::vector<Eigen::MatrixXd>& c) {  // mean ||log C||_F² = mean Σ log²(λ)
  double d = 0;
  for (const auto& m : c) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m);
    d += es.eigenvalues().array().max(1e-300).log().square().sum();
  }
  return c.empty() ? 0.0 : d / static_cast<double>(c.size());
}
}  // namespace

ProcrustesFit procrustesAlign(const EpochSet& source, EpochSet& target, const std::vector<std::size_t>& calibration,
                              const Recentring& r) {
  ProcrustesFit fit;
  const Eigen::Index n = target.data.empty() ? 0 : target.data[0].rows();
  fit.rotation = Eigen::MatrixXd::Identity(n, n);
  if (calibration.empty() || source.size() == 0) return fit;
  std::vector<Eigen::MatrixXd> src(source.size());
  for (std::size_t t = 0; t < source.size(); ++t) src[t] = windowCovariance(r, source, t);
  std::vector<Eigen::MatrixXd> all(target.size());
  for (std::size_t t = 0; t < target.size(); ++t) all[t] = windowCovariance(r, target, t);
  std::vector<Eigen::MatrixXd> cal;
  for (const auto t : calibration) cal.push_back(all[t]);
  const double ds = dispersion(src), dt = dispersion(cal);
  if (ds > 0 && dt > 0 && std::isfinite(ds / dt)) fit.stretch = std::sqrt(ds / dt);
  const double half = 0.5 * (fit.stretch - 1.0);
  for (std::size_t t = 0; t < target.size(); ++t) {  // stretch: samples by C_t^((p-1)/2), covariances C_t^p
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(all[t]);
    const Eigen::VectorXd lam = es.eigenvalues().array().max(1e-300);
    const Eigen::MatrixXd& v = es.eigenvectors();
    if (half != 0.0) target.data[t] = v * lam.array().pow(half).matrix().asDiagonal() * v.transpose() * target.data[t];
    all[t] = v * lam.array().pow(fit.stretch).matrix().asDiagonal() * v.transpose();
  }
  std::vector<Eigen::MatrixXd> a, b;  // the class means, source and stretched target
  for (int c = 0; c < static_cast<int>(source.classes.size()); ++c) {
    std::vector<Eigen::MatrixXd> sc, tc;
    for (std::size_t t = 0; t < source.size(); ++t)
      if (source.label[t] == c) sc.push_back(src[t]);
    for (const auto t : calibration)
      if (target.label[t] == c) tc.push_back(all[t]);
    if (sc.empty() || tc.empty()) continue;
    a.push_back(parts::riemannianMean(sc));
    b.push_back(parts::riemannianMean(tc));
  }
  fit.classes = static_cast<int>(a.size());
  fit.rotation = procrustesRotation(a, b);
  for (auto& x : target.data) x = fit.rotation * x;
  return fit;
}

nlohmann::json recentringJson(const Recentring& r) {
  if (!r.on) return {{"recentre", false}};
  return {{"recentre", true},   {"band_hz", {r.lo_hz, r.hi_hz}}, {"rest_s", r.rest_s},
          {"rest_windows", r.rest_windows}, {"per_class", r.per_class}};
}

}  // namespace sabci::decode
