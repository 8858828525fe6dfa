#include "sabci/eeg/signal_quality.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace sabci::eeg {

const char* qualityName(Quality q) {
  switch (q) {
    case Quality::kGood:
      return "good";
    case Quality::kFair:
      return "fair";
    case Quality::kBad:
      return "bad";
  }
  return "?";
}

ChannelQuality channelQuality(const float* x, std::size_t n, std::size_t stride, double fs, double mains_hz,
                              const QualityLimits& lim) {
  ChannelQuality q;
  if (n == 0 || fs <= 0) {
    q.quality = Quality::kBad;
    q.reason = "no samples";
    return q;
  }
  double mean = 0;
  for (std::size_t i = 0; i < n; ++i) mean += x[i * stride];
  mean /= static_cast<double>(n);
  double ss = 0;
  // Goertzel at the mains frequency: s[i] = x[i] + 2 cos(w) s[i-1] - s[i-2]; the DFT bin's
  // power is s1² + s2² - 2 cos(w) s1 s2. A sinusoid of amplitude A over n samples gives
  // |X| = A n / 2, so its RMS is |X| sqrt(2) / n.
  const double w = 2.0 * std::numbers::pi * mains_hz / fs, coeff = 2.0 * std::cos(w);
  double s1 = 0, s2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = x[i * stride] - mean;
    ss += v * v;
    const double s0 = v + coeff * s1 - s2;
    s2 = s1;
    s1 = s0;
  }
  q.rms_uv = std::sqrt(ss / static_cast<double>(n));
  const double power = std::max(0.0, s1 * s1 + s2 * s2 - coeff * s1 * s2);
  q.line_uv = std::sqrt(power) * std::sqrt(2.0) / static_cast<double>(n);

  auto worsen = [&](Quality to, const std::string& why) {
    if (static_cast<int>(to) > static_cast<int>(q.quality)) {
      q.quality = to;
      q.reason = why;
    }
  };
  char buf[64];
  if (q.rms_uv < lim.flat_uv) {
    worsen(Quality::kBad, "flat");
  } else if (q.rms_uv > lim.max_rms_uv) {
    std::snprintf(buf, sizeof buf, "RMS %.0f uV", q.rms_uv);
    worsen(Quality::kBad, buf);
  } else if (q.rms_uv > lim.fair_rms_uv) {
    std::snprintf(buf, sizeof buf, "RMS %.0f uV", q.rms_uv);
    worsen(Quality::kFair, buf);
  }
  if (q.line_uv > lim.max_line_uv) {
    std::snprintf(buf, sizeof buf, "line noise %.1f uV", q.line_uv);
    worsen(Quality::kBad, buf);
  } else if (q.line_uv > lim.fair_line_uv) {
    std::snprintf(buf, sizeof buf, "line noise %.1f uV", q.line_uv);
    worsen(Quality::kFair, buf);
  }
  return q;
}

}  // namespace sabci::eeg
