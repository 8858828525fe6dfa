#include "sabci/decode/artefact_gate.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pipeline_parts.hpp"
#include "sabci/decode/epochs.hpp"
#include "sabci/dsp/iir.hpp"

namespace sabci::decode {

void subtractEog(const Eigen::MatrixXd& b, const double* n, double* y) {
  const Eigen::Index k = b.rows(), c = b.cols();
  for (Eigen::Index j = 0; j < c; ++j) {
    double s = 0;
    for (Eigen::Index i = 0; i < k; ++i) s += b(i, j) * n[i];
    y[j] -= s;
  }
}

EogFit::EogFit(std::size_t eog, std::size_t eeg)
    : nn_(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(eog), static_cast<Eigen::Index>(eog))),
      ny_(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(eog), static_cast<Eigen::Index>(eeg))) {}

void EogFit::add(const std::vector<double>& x, std::size_t stride, const std::vector<std::size_t>& eog,
                 const std::vector<std::size_t>& eeg, std::size_t samples, double fs) {
  if (samples == 0) return;
  const std::size_t k = eog.size(), c = eeg.size(), w = k + c;
  // the EOG and EEG channels band-passed 0.2-5 Hz, where the eyes' signal is (gaze shifts held for
  // seconds, blinks of 0.3 s): the electrodes' slow drifts below and the EOG channel's own EEG
  // and mains above are not the eyes' and would bias b towards 0 (noise in the regressor); the
  // spread through the head does not depend on frequency, so b applies to the whole signal
  std::vector<double> z(samples * w);
  for (std::size_t s = 0; s < samples; ++s) {
    const double* row = &x[s * stride];
    for (std::size_t i = 0; i < k; ++i) z[s * w + i] = row[eog[i]];
    for (std::size_t j = 0; j < c; ++j) z[s * w + k + j] = row[eeg[j]];
  }
  if (fs > 20) {
    dsp::SosFilter band(dsp::butterworth(2, dsp::FilterType::kBandPass, fs, 0.2, 5.0), w);
    band.process(z.data(), samples);
  }
  const auto K = static_cast<Eigen::Index>(k), C = static_cast<Eigen::Index>(c);
  Eigen::VectorXd mn = Eigen::VectorXd::Zero(K), my = Eigen::VectorXd::Zero(C);
  for (std::size_t s = 0; s < samples; ++s) {
    for (Eigen::Index i = 0; i < K; ++i) mn(i) += z[s * w + static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < C; ++j) my(j) += z[s * w + k + static_cast<std::size_t>(j)];
  }
  mn /= static_cast<double>(samples);
  my /= static_cast<double>(samples);
  Eigen::VectorXd n(K), y(C);
  for (std::size_t s = 0; s < samples; ++s) {
    for (Eigen::Index i = 0; i < K; ++i) n(i) = z[s * w + static_cast<std::size_t>(i)] - mn(i);
    for (Eigen::Index j = 0; j < C; ++j) y(j) = z[s * w + k + static_cast<std::size_t>(j)] - my(j);
    nn_.noalias() += n * n.transpose();
    ny_.noalias() += n * y.transpose();
  }
  samples_ += samples;
}

std::optional<Eigen::MatrixXd> EogFit::solve() const {
  if (samples_ < 2 || nn_.rows() == 0) return std::nullopt;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(nn_);
  // a flat EOG (or two EOG channels that are one) has no inverse worth using
  const double top = nn_.diagonal().maxCoeff();
  if (ldlt.info() != Eigen::Success || !(top > 0) || ldlt.vectorD().minCoeff() <= 1e-9 * top) return std::nullopt;
  Eigen::MatrixXd b = ldlt.solve(ny_);
  if (!b.allFinite()) return std::nullopt;
  return b;
}

namespace {
// the covariance the potato reads: the window, band-passed from the epoch's first sample
Eigen::MatrixXd potatoCovariance(const Potato& p, const EpochSet& e, std::size_t t) {
  const dsp::Sos sos = parts::bandPass(e.fs, p.lo_hz, std::min(p.hi_hz, 0.45 * e.fs));
  return parts::oasCovariance(parts::bandWindow(e, t, sos, parts::Phase::kCausal));
}
double logDistance(const Eigen::MatrixXd& whiten, const Eigen::MatrixXd& c) {
  return std::log(std::max(std::sqrt(parts::riemannDistance2(whiten, c)), 1e-12));
}
double invSqrt(double x) { return 1.0 / std::sqrt(x); }
}  // namespace

double potatoZ(const Potato& p, const EpochSet& e, std::size_t t) {
  return (logDistance(p.whiten, potatoCovariance(p, e, t)) - p.mean) / p.sd;
}

GateVerdict judge(const ArtefactGate& g, const EpochSet& e, std::size_t t) {
  GateVerdict v;
  if (!g.on || !g.potato) return v;
  v.z = potatoZ(*g.potato, e, t);
  if (!(v.z <= g.potato->threshold)) {  // NaN too: a broken epoch is not decided on
    v.rejected = true;
    char text[64];
    std::snprintf(text, sizeof text, "potato z %.1f > %.0f", v.z, g.potato->threshold);
    v.reason = std::isfinite(v.z) ? text : "potato: the epoch's covariance is not finite";
  }
  return v;
}

PotatoFit fitPotato(const EpochSet& e, double threshold) {
  PotatoFit out;
  Potato& p = out.potato;
  p.threshold = threshold;
  std::vector<Eigen::MatrixXd> cov;
  for (std::size_t t = 0; t < e.size(); ++t) cov.push_back(potatoCovariance(p, e, t));
  std::vector<bool> kept(cov.size(), true);
  for (int it = 0; it < 20; ++it) {
    std::vector<Eigen::MatrixXd> use;
    for (std::size_t t = 0; t < cov.size(); ++t)
      if (kept[t]) use.push_back(cov[t]);
    if (use.size() < 3) break;
    p.whiten = parts::spdFunction(parts::riemannianMean(use), invSqrt);
    std::vector<double> d(cov.size());
    double sum = 0, sum2 = 0;
    for (std::size_t t = 0; t < cov.size(); ++t) {
      d[t] = logDistance(p.whiten, cov[t]);
      if (kept[t]) {
        sum += d[t];
        sum2 += d[t] * d[t];
      }
    }
    const double n = static_cast<double>(use.size());
    p.mean = sum / n;
    p.sd = std::sqrt(std::max(sum2 / n - p.mean * p.mean, 1e-12));
    std::vector<bool> next(cov.size());
    for (std::size_t t = 0; t < cov.size(); ++t) next[t] = (d[t] - p.mean) / p.sd <= threshold;
    if (next == kept) break;
    kept = next;
  }
  for (std::size_t t = 0; t < kept.size(); ++t)
    if (!kept[t]) out.rejected.push_back(t);
  return out;
}

// The model file's "artefact_gate" (artefact_gate.hpp): {"on": false}, or on with its EOG
// regression and its potato when it has them.
nlohmann::json gateJson(const ArtefactGate& g) {
  nlohmann::json j = {{"on", g.on}};
  if (!g.on) return j;
  if (g.eog) j["eog_regression"] = {{"eog", g.eog->eog}, {"b", parts::matrixJson(g.eog->b)}};
  if (g.potato)
    j["potato"] = {{"reference_whitening", parts::matrixJson(g.potato->whiten)},
                   {"log_distance_mean", g.potato->mean},
                   {"log_distance_sd", g.potato->sd},
                   {"threshold_z", g.potato->threshold},
                   {"band_hz", {g.potato->lo_hz, g.potato->hi_hz}}};
  return j;
}

EpochSet withoutTrials(const EpochSet& e, const std::vector<std::size_t>& drop) {
  EpochSet out = e;
  out.data.clear();
  out.label.clear();
  out.source.clear();
  std::size_t k = 0;
  for (std::size_t t = 0; t < e.size(); ++t) {
    if (k < drop.size() && drop[k] == t) {
      ++k;
      continue;
    }
    out.data.push_back(e.data[t]);
    out.label.push_back(e.label[t]);
    out.source.push_back(e.source[t]);
  }
  return out;
}

}  // namespace sabci::decode

namespace sabci::decode {

std::vector<std::size_t> rejectArtefacts(EpochSet& e) {
  // a potato needs a mean of several epochs: with fewer than 3 there is none (and none rejected)
  if (!e.gate.on || e.gate.potato || e.size() < 3) return {};
  PotatoFit fit = fitPotato(e);
  EpochSet kept = withoutTrials(e, fit.rejected);
  kept.gate.potato = std::move(fit.potato);
  e = std::move(kept);
  return fit.rejected;
}

}  // namespace sabci::decode
