#include "sabci/dsp/iir.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sabci::dsp {
namespace {

using C = std::complex<double>;
constexpr double kPi = std::numbers::pi;

struct Zpk {
  std::vector<C> z, p;
  double k = 1;
};

// scipy.signal.zpk2sos with pairing="nearest" (simplified: poles sorted by closeness to the
// unit circle, each with its conjugate, each pair given the zeros nearest to it).
Sos zpkToSos(Zpk d) {
  const std::size_t np = d.p.size();
  while (d.z.size() < np) d.z.push_back(-1.0);
  auto realPairs = [](std::vector<C> v) {
    // group complex conjugates and reals into pairs
    std::vector<std::pair<C, C>> out;
    std::vector<C> reals, cplx;
    for (const C& x : v) (std::abs(x.imag()) < 1e-10 ? reals : cplx).push_back(x);
    std::sort(cplx.begin(), cplx.end(), [](C a, C b) { return a.imag() < b.imag(); });
    std::vector<bool> used(cplx.size(), false);
    for (std::size_t i = 0; i < cplx.size(); ++i) {
      if (used[i] || cplx[i].imag() < 0) continue;
      std::size_t best = i;
      double bd = 1e300;
      for (std::size_t j = 0; j < cplx.size(); ++j)
        if (!used[j] && j != i && std::abs(cplx[j] - std::conj(cplx[i])) < bd) bd = std::abs(cplx[j] - std::conj(cplx[i])), best = j;
      used[i] = used[best] = true;
      out.emplace_back(cplx[i], cplx[best]);
    }
    std::sort(reals.begin(), reals.end(), [](C a, C b) { return a.real() < b.real(); });
    for (std::size_t i = 0; i + 1 < reals.size(); i += 2) out.emplace_back(reals[i], reals[i + 1]);
    if (reals.size() % 2) out.emplace_back(reals.back(), C(0.0));
    return out;
  };
  auto pp = realPairs(d.p), zz = realPairs(d.z);
  // poles closest to the unit circle last (scipy puts them in the last section)
  std::sort(pp.begin(), pp.end(), [](auto& a, auto& b) { return std::abs(a.first) < std::abs(b.first); });
  Sos sos;
  std::vector<bool> zused(zz.size(), false);
  for (const auto& [p1, p2] : pp) {
    std::size_t best = 0;
    double bd = 1e300;
    for (std::size_t j = 0; j < zz.size(); ++j)
      if (!zused[j] && std::abs(zz[j].first - p1) < bd) bd = std::abs(zz[j].first - p1), best = j;
    zused[best] = true;
    const auto [z1, z2] = zz[best];
    Biquad q;
    q.b0 = 1;
    q.b1 = -(z1 + z2).real();
    q.b2 = (z1 * z2).real();
    q.a1 = -(p1 + p2).real();
    q.a2 = (p1 * p2).real();
    sos.push_back(q);
  }
  if (!sos.empty()) {
    sos[0].b0 *= d.k;
    sos[0].b1 *= d.k;
    sos[0].b2 *= d.k;
  }
  return sos;
}

}  // namespace

Sos butterworth(int order, FilterType type, double fs, double f1, double f2) {
  const bool band = type == FilterType::kBandPass || type == FilterType::kBandStop;
  if (order < 1) throw std::invalid_argument("filter order must be at least 1");
  if (!(f1 > 0 && f1 < fs / 2) || (band && !(f2 > f1 && f2 < fs / 2)))
    throw std::invalid_argument("filter edges must lie between 0 and fs/2 (and f1 < f2)");
  // Analog prototype (unit cut-off): poles on the left half of the unit circle.
  std::vector<C> p;
  for (int k = 0; k < order; ++k) p.push_back(-std::exp(C(0, kPi * (-order + 1 + 2 * k) / (2.0 * order))));
  const double fs2 = 2 * fs;
  auto warp = [&](double f) { return fs2 * std::tan(kPi * f / fs); };  // pre-warping
  Zpk a;
  if (type == FilterType::kLowPass) {
    const double w = warp(f1);
    for (C& x : p) a.p.push_back(x * w);
    a.k = std::pow(w, order);
  } else if (type == FilterType::kHighPass) {
    const double w = warp(f1);
    for (C& x : p) a.p.push_back(w / x);
    a.z.assign(order, 0.0);
    C prod = 1;
    for (C& x : p) prod *= -x;
    a.k = (1.0 / prod).real();
  } else {
    const double w1 = warp(f1), w2 = warp(f2), w0 = std::sqrt(w1 * w2), bw = w2 - w1;
    if (type == FilterType::kBandPass) {
      for (C& x : p) {
        const C h = x * bw / 2.0, r = std::sqrt(h * h - w0 * w0);
        a.p.push_back(h + r);
        a.p.push_back(h - r);
      }
      a.z.assign(order, 0.0);
      a.k = std::pow(bw, order);
    } else {
      for (C& x : p) {
        const C h = (bw / 2.0) / x, r = std::sqrt(h * h - w0 * w0);
        a.p.push_back(h + r);
        a.p.push_back(h - r);
      }
      for (int i = 0; i < order; ++i) {
        a.z.push_back(C(0, w0));
        a.z.push_back(C(0, -w0));
      }
      C prod = 1;
      for (C& x : p) prod *= -x;
      a.k = (1.0 / prod).real();
    }
  }
  // Bilinear transform: s -> z = (fs2 + s) / (fs2 - s); zeros at infinity go to z = -1.
  Zpk d;
  C num = 1, den = 1;
  for (const C& z : a.z) {
    d.z.push_back((fs2 + z) / (fs2 - z));
    num *= fs2 - z;
  }
  for (const C& x : a.p) {
    d.p.push_back((fs2 + x) / (fs2 - x));
    den *= fs2 - x;
  }
  while (d.z.size() < d.p.size()) d.z.push_back(-1.0);
  d.k = a.k * (num / den).real();
  return zpkToSos(d);
}

Sos notch(double fs, double f0, double q) {
  if (!(f0 > 0 && f0 < fs / 2)) throw std::invalid_argument("notch frequency must lie between 0 and fs/2");
  const double w0 = 2 * kPi * f0 / fs, bw = w0 / q;
  const double beta = std::tan(bw / 2), gain = 1 / (1 + beta);
  Biquad s;
  s.b0 = gain;
  s.b1 = -2 * gain * std::cos(w0);
  s.b2 = gain;
  s.a1 = -2 * gain * std::cos(w0);
  s.a2 = 2 * gain - 1;
  return {s};
}

Sos cascade(const Sos& a, const Sos& b) {
  Sos s = a;
  s.insert(s.end(), b.begin(), b.end());
  return s;
}

Sos acquisitionChain(double fs, double mains) {
  Sos s = butterworth(4, FilterType::kBandPass, fs, 1.0, std::min(100.0, 0.45 * fs));
  if (mains > 0 && mains < fs / 2) s = cascade(s, notch(fs, mains));
  return s;
}

double magnitude(const Sos& sos, double fs, double f) {
  const C z1 = std::polar(1.0, -2 * kPi * f / fs), z2 = z1 * z1;
  C h = 1;
  for (const Biquad& q : sos) h *= (q.b0 + q.b1 * z1 + q.b2 * z2) / (1.0 + q.a1 * z1 + q.a2 * z2);
  return std::abs(h);
}

void transferFunction(const Sos& sos, std::vector<double>& b, std::vector<double>& a) {
  b = {1.0};
  a = {1.0};
  auto mul = [](const std::vector<double>& x, std::array<double, 3> y) {
    std::vector<double> r(x.size() + 2, 0.0);
    for (std::size_t i = 0; i < x.size(); ++i)
      for (int j = 0; j < 3; ++j) r[i + j] += x[i] * y[j];
    return r;
  };
  for (const Biquad& q : sos) {
    b = mul(b, {q.b0, q.b1, q.b2});
    a = mul(a, {1.0, q.a1, q.a2});
  }
}

SosFilter::SosFilter(Sos sos, std::size_t channels) : sos_(std::move(sos)), channels_(channels) { reset(); }

SosFilter::SosFilter(std::vector<Sos> per_channel) : bank_(std::move(per_channel)) {
  if (bank_.empty()) throw std::invalid_argument("a filter bank needs a filter");
  sos_ = bank_[0];
  channels_ = bank_.size();
  const std::size_t ns = sos_.size(), nc = channels_;
  coef_.assign(ns * 5 * nc, 0.0);
  for (std::size_t c = 0; c < nc; ++c) {
    if (bank_[c].size() != ns) throw std::invalid_argument("a filter bank's filters need as many sections each");
    for (std::size_t k = 0; k < ns; ++k) {
      const Biquad& q = bank_[c][k];
      const double v[5] = {q.b0, q.b1, q.b2, q.a1, q.a2};
      for (int j = 0; j < 5; ++j) coef_[(k * 5 + static_cast<std::size_t>(j)) * nc + c] = v[j];
    }
  }
  reset();
}

void SosFilter::reset() {
  state_.assign(channels_ * sos_.size() * 2, 0.0);
  frame_.assign(channels_, 0.0);
}

// The state is [section][0 | 1][channel]: the channel loop innermost and contiguous, so that the
// compiler can run several channels in one vector instruction.
template <class T>
void SosFilter::run(T* data, std::size_t samples, bool backward) {
  const std::size_t ns = sos_.size(), nc = channels_;
  if (nc == 1) {  // one channel: its value in a register through the sections
    for (std::size_t i = 0; i < samples; ++i) {
      T* v = data + (backward ? samples - 1 - i : i);
      double x = *v;
      for (std::size_t k = 0; k < ns; ++k) {
        const Biquad& q = sos_[k];
        double* st = &state_[2 * k];
        const double y = q.b0 * x + st[0];
        st[0] = q.b1 * x - q.a1 * y + st[1];
        st[1] = q.b2 * x - q.a2 * y;
        x = y;
      }
      *v = static_cast<T>(x);
    }
    return;
  }
  std::vector<double>& x = frame_;
  for (std::size_t i = 0; i < samples; ++i) {
    T* frame = data + (backward ? samples - 1 - i : i) * nc;
    for (std::size_t c = 0; c < nc; ++c) x[c] = frame[c];
    for (std::size_t k = 0; k < ns; ++k) {
      const Biquad& q = sos_[k];
      double* s0 = &state_[(2 * k) * nc];
      double* s1 = s0 + nc;
      for (std::size_t c = 0; c < nc; ++c) {
        const double in = x[c];
        const double y = q.b0 * in + s0[c];
        s0[c] = q.b1 * in - q.a1 * y + s1[c];
        s1[c] = q.b2 * in - q.a2 * y;
        x[c] = y;
      }
    }
    for (std::size_t c = 0; c < nc; ++c) frame[c] = static_cast<T>(x[c]);
  }
}

// Doubles: one section at a time over the whole block, in place (every section's output is a
// double either way, so the numbers are those of run()); the state of a channel stays in a
// register across the block.
void SosFilter::runSections(double* data, std::size_t samples, bool backward) {
  const std::size_t nc = channels_;
  for (std::size_t k = 0; k < sos_.size(); ++k) {
    const Biquad q = sos_[k];
    double* s0 = &state_[(2 * k) * nc];
    double* s1 = s0 + nc;
    for (std::size_t i = 0; i < samples; ++i) {
      double* frame = data + (backward ? samples - 1 - i : i) * nc;
      for (std::size_t c = 0; c < nc; ++c) {
        const double in = frame[c];
        const double y = q.b0 * in + s0[c];
        s0[c] = q.b1 * in - q.a1 * y + s1[c];
        s1[c] = q.b2 * in - q.a2 * y;
        frame[c] = y;
      }
    }
  }
}

namespace {
// One section of a bank on one sample of every channel (restrict: the compiler vectorises it).
inline void bankSection(double* __restrict frame, double* __restrict s0, double* __restrict s1,
                        const double* __restrict b0, const double* __restrict b1, const double* __restrict b2,
                        const double* __restrict a1, const double* __restrict a2, std::size_t nc) {
  for (std::size_t c = 0; c < nc; ++c) {
    const double in = frame[c];
    const double y = b0[c] * in + s0[c];
    s0[c] = b1[c] * in - a1[c] * y + s1[c];
    s1[c] = b2[c] * in - a2[c] * y;
    frame[c] = y;
  }
}
}  // namespace

// A bank's loop is runSections' with each channel's own coefficients. One loop could serve both
// (the same coefficients in every channel's slot), but loading five coefficient vectors per
// section costs the uniform filter about 25 % (bench_decode: ts-lr 1.9 -> 2.45 ms a trial).
void SosFilter::runBank(double* data, std::size_t samples, bool backward) {
  const std::size_t nc = channels_;
  for (std::size_t k = 0; k < sos_.size(); ++k) {
    const double *b0 = &coef_[(k * 5) * nc], *b1 = b0 + nc, *b2 = b1 + nc, *a1 = b2 + nc, *a2 = a1 + nc;
    double* s0 = &state_[(2 * k) * nc];
    double* s1 = s0 + nc;
    for (std::size_t i = 0; i < samples; ++i)
      bankSection(data + (backward ? samples - 1 - i : i) * nc, s0, s1, b0, b1, b2, a1, a2, nc);
  }
}

void SosFilter::process(float* data, std::size_t samples) {
  if (!bank_.empty()) throw std::logic_error("a filter bank filters doubles");
  run(data, samples, false);
}
// Many channels vectorise across channels one section at a time; a few run faster sample by sample,
// the sections of consecutive samples overlapping in the processor. The same numbers either way.
void SosFilter::process(double* data, std::size_t samples) {
  if (!bank_.empty()) runBank(data, samples, false);
  else if (channels_ >= 8) runSections(data, samples, false);
  else run(data, samples, false);
}
void SosFilter::processBackward(double* data, std::size_t samples) {
  if (!bank_.empty()) runBank(data, samples, true);
  else if (channels_ >= 8) runSections(data, samples, true);
  else run(data, samples, true);
}

std::vector<double> filter(const Sos& sos, const std::vector<double>& x) {
  std::vector<double> y = x;
  SosFilter f(sos, 1);
  f.process(y.data(), y.size());
  return y;
}

std::size_t filtfiltPadding(const Sos& sos) {
  std::size_t zeros_b = 0, zeros_a = 0;
  for (const Biquad& q : sos) {
    zeros_b += q.b2 == 0.0;
    zeros_a += q.a2 == 0.0;
  }
  return 3 * (2 * sos.size() + 1 - std::min(zeros_b, zeros_a));
}

namespace {
// The steady-state state of each section for a unit step (scipy.signal.sosfilt_zi), scaled by
// the gains of the sections before it.
std::vector<std::array<double, 2>> unitStepState(const Sos& sos) {
  std::vector<std::array<double, 2>> zi(sos.size());
  double scale = 1;
  for (std::size_t k = 0; k < sos.size(); ++k) {
    const Biquad& q = sos[k];
    // (I - A^T) zi = B, A the companion matrix of a, B = b[1:] - a[1:] b0
    const double B0 = q.b1 - q.a1 * q.b0, B1 = q.b2 - q.a2 * q.b0;
    const double m00 = 1 + q.a1, m01 = -1, m10 = q.a2, m11 = 1;
    const double det = m00 * m11 - m01 * m10;
    zi[k] = {scale * (B0 * m11 - m01 * B1) / det, scale * (m00 * B1 - m10 * B0) / det};
    scale *= (q.b0 + q.b1 + q.b2) / (1 + q.a1 + q.a2);
  }
  return zi;
}

}  // namespace

void SosFilter::settle(const double* frame) {
  const std::size_t ns = sos_.size();
  const auto uniform = unitStepState(sos_);
  for (std::size_t c = 0; c < channels_; ++c) {
    const auto zi = bank_.empty() ? uniform : unitStepState(bank_[c]);
    for (std::size_t k = 0; k < ns; ++k) {
      state_[(2 * k) * channels_ + c] = zi[k][0] * frame[c];
      state_[(2 * k + 1) * channels_ + c] = zi[k][1] * frame[c];
    }
  }
}

namespace {
// scipy.signal.sosfiltfilt with filter f: odd extension of padlen samples at both ends, steady-
// state initial conditions; the backward pass stops at `from`.
void filtfiltWith(SosFilter& f, std::size_t padlen, double* data, std::size_t samples, std::size_t channels,
                  std::size_t from) {
  if (samples <= padlen) throw std::invalid_argument("signal too short for zero-phase filtering");
  if (channels == 0) return;
  from = std::min(from, samples);
  const std::size_t n = samples + 2 * padlen;
  std::vector<double> ext(n * channels);
  auto x = [&](std::size_t s, std::size_t c) { return data[s * channels + c]; };
  for (std::size_t c = 0; c < channels; ++c) {
    for (std::size_t i = 1; i <= padlen; ++i) {
      ext[(padlen - i) * channels + c] = 2 * x(0, c) - x(i, c);
      ext[(padlen + samples - 1 + i) * channels + c] = 2 * x(samples - 1, c) - x(samples - 1 - i, c);
    }
  }
  std::copy(data, data + samples * channels, ext.begin() + static_cast<long>(padlen * channels));
  f.settle(ext.data());
  f.process(ext.data(), n);
  // backwards from the end; outputs before `from` are not wanted and depend on nothing after them
  const std::size_t first = padlen + from;
  f.settle(ext.data() + (n - 1) * channels);
  f.processBackward(ext.data() + first * channels, n - first);
  std::copy(ext.begin() + static_cast<long>(first * channels), ext.begin() + static_cast<long>((padlen + samples) * channels),
            data + from * channels);
}
}  // namespace

void filtfilt(const Sos& sos, double* data, std::size_t samples, std::size_t channels, std::size_t from) {
  SosFilter f(sos, channels);
  filtfiltWith(f, filtfiltPadding(sos), data, samples, channels, from);
}

void filtfilt(const std::vector<Sos>& per_channel, double* data, std::size_t samples, std::size_t from) {
  SosFilter f(per_channel);
  std::size_t padlen = 0;
  for (const Sos& s : per_channel) padlen = std::max(padlen, filtfiltPadding(s));
  filtfiltWith(f, padlen, data, samples, per_channel.size(), from);
}

std::vector<double> filtfilt(const Sos& sos, const std::vector<double>& x) {
  std::vector<double> y = x;
  filtfilt(sos, y.data(), y.size(), 1);
  return y;
}

}  // namespace sabci::dsp
