#include "sabci/dsp/spectrum.hpp"

#include <cmath>
#include <numbers>

namespace sabci::dsp {

void fft(std::vector<std::complex<double>>& x) {
  const std::size_t n = x.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {  // bit reversal
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double ang = -2 * std::numbers::pi / static_cast<double>(len);
    const std::complex<double> wl(std::cos(ang), std::sin(ang));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const auto u = x[i + k], v = x[i + k + len / 2] * w;
        x[i + k] = u + v;
        x[i + k + len / 2] = u - v;
        w *= wl;
      }
    }
  }
}

Psd welch(const std::vector<double>& x, double fs, std::size_t nfft) {
  Psd p;
  p.df_hz = fs / static_cast<double>(nfft);
  p.power.assign(nfft / 2 + 1, 0.0);
  if (x.size() < nfft) return p;
  std::vector<double> win(nfft);
  double wss = 0;
  for (std::size_t i = 0; i < nfft; ++i) {
    win[i] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(nfft));
    wss += win[i] * win[i];
  }
  std::vector<std::complex<double>> buf(nfft);
  int segments = 0;
  for (std::size_t start = 0; start + nfft <= x.size(); start += nfft / 2) {
    double mean = 0;
    for (std::size_t i = 0; i < nfft; ++i) mean += x[start + i];
    mean /= static_cast<double>(nfft);
    for (std::size_t i = 0; i < nfft; ++i) buf[i] = (x[start + i] - mean) * win[i];
    fft(buf);
    for (std::size_t k = 0; k <= nfft / 2; ++k) {
      double v = std::norm(buf[k]) / (fs * wss);
      if (k != 0 && k != nfft / 2) v *= 2;  // one-sided
      p.power[k] += v;
    }
    ++segments;
  }
  for (auto& v : p.power) v /= segments;
  return p;
}

double bandPower(const Psd& psd, double lo, double hi) {
  double s = 0;
  for (std::size_t k = 0; k < psd.power.size(); ++k) {
    const double f = psd.frequency(k);
    if (f >= lo && f <= hi) s += psd.power[k] * psd.df_hz;
  }
  return s;
}

}  // namespace sabci::dsp
