#pragma once
// IIR filters as second-order sections (paper section 3.2: the acquisition chain is a
// fourth-order 1-100 Hz Butterworth band-pass and a 60 Hz notch; section 3.3: fourth-order
// Butterworth band-passes per feature). Design by the bilinear transform with pre-warping from
// the analog Butterworth prototype, as scipy.signal.butter(..., output="sos") does, so a
// band-pass of order N has 2N poles.
#include <array>
#include <complex>
#include <vector>

namespace sabci::dsp {

struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;  // a0 = 1
};
using Sos = std::vector<Biquad>;

enum class FilterType { kLowPass, kHighPass, kBandPass, kBandStop };

// f1 (and f2 for band filters) in Hz. Throws std::invalid_argument for edges outside (0, fs/2).
Sos butterworth(int order, FilterType type, double fs, double f1, double f2 = 0.0);
// Second-order IIR notch at f0 with quality factor Q (scipy.signal.iirnotch).
Sos notch(double fs, double f0, double q = 30.0);
// The paper's acquisition chain: 4th-order 1-100 Hz band-pass (upper edge capped below
// Nyquist) followed by a notch at the mains frequency.
Sos acquisitionChain(double fs, double mains_hz = 60.0);
Sos cascade(const Sos& a, const Sos& b);

// |H(e^{jw})| at frequency f (Hz).
double magnitude(const Sos& sos, double fs, double f);
// The whole cascade as one transfer function b(z)/a(z), for comparisons with other tools.
void transferFunction(const Sos& sos, std::vector<double>& b, std::vector<double>& a);

// Streaming filter of many channels: keeps its state across chunks (transposed direct form II).
class SosFilter {
 public:
  SosFilter() = default;
  SosFilter(Sos sos, std::size_t channels);
  // A filter bank: channel c through per_channel[c] (the same number of sections each; doubles
  // only). Throws std::invalid_argument for none or unequal section counts.
  explicit SosFilter(std::vector<Sos> per_channel);
  // In place, sample-major data [s * channels + c].
  void process(float* data, std::size_t samples);
  void process(double* data, std::size_t samples);
  // From the last sample to the first (the backward pass of a zero-phase filter).
  void processBackward(double* data, std::size_t samples);
  void reset();
  // Each channel's state as after a long run of the value frame[c] (scipy's sosfilt_zi x frame[c]).
  void settle(const double* frame);
  const Sos& sos() const { return sos_; }

 private:
  template <class T>
  void run(T* data, std::size_t samples, bool backward);
  void runSections(double* data, std::size_t samples, bool backward);
  void runBank(double* data, std::size_t samples, bool backward);
  Sos sos_;
  std::vector<Sos> bank_;      // a filter per channel (empty: sos_ for all)
  std::vector<double> coef_;   // the bank's [section][b0 b1 b2 a1 a2][channel]
  std::size_t channels_ = 0;
  std::vector<double> state_;  // [section][2][channel]
  std::vector<double> frame_;  // one sample of every channel, while filtering
};

// One channel, one shot.
std::vector<double> filter(const Sos& sos, const std::vector<double>& x);
// Zero-phase forward-backward filtering with odd padding and steady-state initial conditions,
// as scipy.signal.sosfiltfilt.
// Throws std::invalid_argument for a signal not longer than filtfiltPadding(sos).
std::vector<double> filtfilt(const Sos& sos, const std::vector<double>& x);
// The same for many channels at once, in place, sample-major data [s * channels + c]. Samples
// before `from` are left as they were (the backward pass stops there; what it gives from `from`
// on is the same).
void filtfilt(const Sos& sos, double* data, std::size_t samples, std::size_t channels, std::size_t from = 0);
// A bank: channel c through per_channel[c] (as SosFilter's bank).
void filtfilt(const std::vector<Sos>& per_channel, double* data, std::size_t samples, std::size_t from = 0);
std::size_t filtfiltPadding(const Sos& sos);  // scipy's padlen: 3 (2 sections + 1 - zeros)

}  // namespace sabci::dsp
