#pragma once
// Autoregressive spectra by Burg's method (maximum entropy), as BCI2000's offline analysis
// estimates the spectra behind its r² maps.
#include <vector>

namespace sabci::dsp {

struct ArModel {
  std::vector<double> a;  // a[0] = 1, x[n] = -sum_{k>=1} a[k] x[n-k] + e[n]
  double noise_variance = 0;
};

ArModel burg(const std::vector<double>& x, int order);
// One-sided PSD of the AR model at frequency f (Hz), sampling rate fs.
double arPsd(const ArModel& m, double fs, double f);

}  // namespace sabci::dsp
