#include "sabci/dsp/burg.hpp"

#include <complex>
#include <numbers>
#include <numeric>

namespace sabci::dsp {

ArModel burg(const std::vector<double>& x, int order) {
  const std::size_t n = x.size();
  ArModel m;
  m.a.assign(1, 1.0);
  const double mean = n ? std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n) : 0.0;
  std::vector<double> f(n), b(n);
  double e = 0;
  for (std::size_t i = 0; i < n; ++i) {
    f[i] = b[i] = x[i] - mean;
    e += f[i] * f[i];
  }
  e /= static_cast<double>(std::max<std::size_t>(n, 1));
  for (int k = 1; k <= order && static_cast<std::size_t>(k) < n; ++k) {
    double num = 0, den = 0;
    for (std::size_t i = static_cast<std::size_t>(k); i < n; ++i) {
      num += f[i] * b[i - 1];
      den += f[i] * f[i] + b[i - 1] * b[i - 1];
    }
    const double kk = den > 0 ? -2.0 * num / den : 0.0;  // reflection coefficient
    std::vector<double> a(m.a.size() + 1, 0.0);
    for (std::size_t i = 0; i < m.a.size(); ++i) a[i] = m.a[i];
    for (std::size_t i = 1; i < a.size(); ++i) a[i] += kk * m.a[a.size() - 1 - i];
    m.a = a;
    for (std::size_t i = n - 1; i >= static_cast<std::size_t>(k); --i) {
      const double fi = f[i];
      f[i] = fi + kk * b[i - 1];
      b[i] = b[i - 1] + kk * fi;
    }
    e *= 1 - kk * kk;
  }
  m.noise_variance = e;
  return m;
}

double arPsd(const ArModel& m, double fs, double f) {
  std::complex<double> d = 0;
  for (std::size_t k = 0; k < m.a.size(); ++k) d += m.a[k] * std::polar(1.0, -2 * std::numbers::pi * f * k / fs);
  return 2.0 * m.noise_variance / (fs * std::norm(d));
}

}  // namespace sabci::dsp
