#include "sabci/decode/r2_map.hpp"

#include <cmath>

#include "sabci/dsp/burg.hpp"
#include "sabci/dsp/spatial.hpp"

namespace sabci::decode {

double r2(const std::vector<double>& v, const std::vector<int>& y) {
  const double n = static_cast<double>(v.size());
  double mv = 0, my = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    mv += v[i];
    my += y[i];
  }
  mv /= n;
  my /= n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    sxy += (v[i] - mv) * (y[i] - my);
    sxx += (v[i] - mv) * (v[i] - mv);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 0 || syy <= 0) return NAN;
  const double r = sxy / std::sqrt(sxx * syy);
  return r * r;
}

R2Map r2Map(const EpochSet& e, int a, int b, const R2Options& o, const std::vector<std::size_t>& trials_in) {
  std::vector<std::size_t> trials = trials_in;
  if (trials.empty())
    for (std::size_t i = 0; i < e.size(); ++i) trials.push_back(i);
  std::vector<std::size_t> use;
  std::vector<int> y;
  for (auto t : trials)
    if (e.label[t] == a || e.label[t] == b) {
      use.push_back(t);
      y.push_back(e.label[t] == b ? 1 : 0);
    }
  R2Map m;
  m.channels = e.channels;
  for (double f = o.f_min_hz; f <= o.f_max_hz + 1e-9 && f < e.fs / 2; f += o.step_hz) m.freqs_hz.push_back(f);
  const auto nc = static_cast<Eigen::Index>(e.channels.size()), nf = static_cast<Eigen::Index>(m.freqs_hz.size());
  m.r2.setZero(nc, nf);
  m.signed_r2.setZero(nc, nf);
  // Laplacian: each channel with its own neighbourhood size (small where the montage is dense).
  Eigen::MatrixXd spatial = Eigen::MatrixXd::Identity(nc, nc);
  if (o.laplacian)
    for (Eigen::Index c = 0; c < nc; ++c)
      spatial.row(c) = dsp::laplacianMatrix(e.channels, dsp::laplacianFor(e.channels, static_cast<std::size_t>(c))).row(c);
  const std::size_t off = e.windowOffset(), len = e.windowSamples();
  std::vector<std::vector<double>> power(static_cast<std::size_t>(nc * nf), std::vector<double>(use.size()));
  std::vector<double> x(len);
  for (std::size_t t = 0; t < use.size(); ++t) {
    const Eigen::MatrixXd filtered = spatial * e.data[use[t]].middleCols(static_cast<Eigen::Index>(off), static_cast<Eigen::Index>(len));
    for (Eigen::Index c = 0; c < nc; ++c) {
      for (std::size_t s = 0; s < len; ++s) x[s] = filtered(c, static_cast<Eigen::Index>(s));
      const dsp::ArModel ar = dsp::burg(x, o.ar_order);
      for (Eigen::Index f = 0; f < nf; ++f) power[static_cast<std::size_t>(c * nf + f)][t] = dsp::arPsd(ar, e.fs, m.freqs_hz[static_cast<std::size_t>(f)]);
    }
  }
  for (Eigen::Index c = 0; c < nc; ++c)
    for (Eigen::Index f = 0; f < nf; ++f) {
      const auto& v = power[static_cast<std::size_t>(c * nf + f)];
      const double r = r2(v, y);
      double m1 = 0, m0 = 0;
      int n1 = 0, n0 = 0;
      for (std::size_t i = 0; i < v.size(); ++i) (y[i] ? (m1 += v[i], ++n1) : (m0 += v[i], ++n0));
      const double sign = (n1 && n0 && m1 / n1 < m0 / n0) ? -1.0 : 1.0;
      m.r2(c, f) = std::isfinite(r) ? r : 0.0;
      m.signed_r2(c, f) = sign * m.r2(c, f);
    }
  return m;
}

std::vector<Feature> selectFeatures(const R2Map& m, int k, double hw) {
  std::vector<Feature> out;
  Eigen::MatrixXd r = m.r2;
  for (int i = 0; i < k; ++i) {
    Eigen::Index bc = 0, bf = 0;
    const double best = r.maxCoeff(&bc, &bf);
    if (!(best > 0)) break;
    const double f = m.freqs_hz[static_cast<std::size_t>(bf)];
    Feature ft{static_cast<std::size_t>(bc), std::max(0.5, f - hw), f + hw, best};
    out.push_back(ft);
    for (Eigen::Index j = 0; j < r.cols(); ++j)  // no overlapping band on this channel
      if (std::abs(m.freqs_hz[static_cast<std::size_t>(j)] - f) <= 2 * hw) r(bc, j) = 0;
  }
  return out;
}

std::vector<Feature> selectPaperFeatures(const R2Map& m, const PaperSelection& sel) {
  std::vector<Feature> out;
  Eigen::MatrixXd r = m.r2;
  const auto nf = static_cast<Eigen::Index>(m.freqs_hz.size());
  for (Eigen::Index f = 0; f < nf; ++f)  // only the search band
    if (m.freqs_hz[static_cast<std::size_t>(f)] < sel.search_lo_hz || m.freqs_hz[static_cast<std::size_t>(f)] > sel.search_hi_hz)
      r.col(f).setZero();
  double first = 0;
  for (int i = 0; i < sel.max_features; ++i) {
    Eigen::Index bc = 0, bf = 0;
    const double best = r.maxCoeff(&bc, &bf);
    if (!(best > 0)) break;
    if (i == 0) first = best;
    if (i >= sel.min_features && best < first / 2) break;
    // the run around the cell where r² >= best / 2 (on the map, inside the search band)
    Eigen::Index lo = bf, hi = bf;
    auto inside = [&](Eigen::Index f) {
      const double hz = m.freqs_hz[static_cast<std::size_t>(f)];
      return hz >= sel.search_lo_hz && hz <= sel.search_hi_hz && m.r2(bc, f) >= best / 2;
    };
    while (lo > 0 && inside(lo - 1)) --lo;
    while (hi + 1 < nf && inside(hi + 1)) ++hi;
    const double run = m.freqs_hz[static_cast<std::size_t>(hi)] - m.freqs_hz[static_cast<std::size_t>(lo)] + 1.0;
    const double width = run <= 3 ? 2.0 : run <= 5 ? 4.0 : 6.0;
    const double f = m.freqs_hz[static_cast<std::size_t>(bf)];
    double b0 = f - width / 2, b1 = f + width / 2;
    if (b0 < sel.search_lo_hz) b1 += sel.search_lo_hz - b0, b0 = sel.search_lo_hz;
    if (b1 > sel.search_hi_hz) b0 -= b1 - sel.search_hi_hz, b1 = sel.search_hi_hz;
    out.push_back({static_cast<std::size_t>(bc), b0, b1, best});
    // no later cell on this channel whose narrowest band overlaps this one (wider ones may, as
    // the paper's own do: S2's C4 17-21 and 19-23)
    for (Eigen::Index j = 0; j < nf; ++j) {
      const double hz = m.freqs_hz[static_cast<std::size_t>(j)];
      if (hz > b0 - 1.0 && hz < b1 + 1.0) r(bc, j) = 0;  // a 2 Hz band around hz would reach into [b0, b1]
    }
  }
  return out;
}

}  // namespace sabci::decode
