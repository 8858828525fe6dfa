#pragma once
// Spectra: radix-2 FFT and Welch's averaged periodogram (Hann window, 50 % overlap), and band
// power from a one-sided PSD.
#include <complex>
#include <vector>

namespace sabci::dsp {

// In place, size a power of two.
void fft(std::vector<std::complex<double>>& x);

struct Psd {
  double df_hz = 0;
  std::vector<double> power;  // one-sided, µV²/Hz, bins 0 .. nfft/2
  double frequency(std::size_t k) const { return static_cast<double>(k) * df_hz; }
};

// Welch PSD of x (segments of nfft, a power of two) at sampling rate fs.
Psd welch(const std::vector<double>& x, double fs, std::size_t nfft);
// ∫ PSD over [lo, hi] Hz (µV²).
double bandPower(const Psd& psd, double lo_hz, double hi_hz);

}  // namespace sabci::dsp
