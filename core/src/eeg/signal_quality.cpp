#include "sabci/eeg/signal_quality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "sabci/eeg/montage.hpp"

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

QualityCheck checkChannels(const std::vector<std::string>& labels, const float* x, std::size_t n, double fs,
                           double mains_hz, const QualityLimits& lim) {
  QualityCheck out;
  const std::size_t nc = labels.size();
  std::vector<bool> eeg(nc);
  std::vector<double> eeg_rms;
  for (std::size_t c = 0; c < nc; ++c) {
    eeg[c] = montage::kindOf(labels[c]) == montage::ChannelKind::kEeg;
    QualityLimits l = lim;
    if (!eeg[c]) l.max_rms_uv = l.fair_rms_uv = 1e30;  // an EOG's size is the eyes'
    ChannelQuality q = channelQuality(x + c, n, nc, fs, mains_hz, l);
    auto worsen = [&q](Quality to, const std::string& why) {
      if (static_cast<int>(to) > static_cast<int>(q.quality)) {
        q.quality = to;
        q.reason = why;
      }
    };
    if (n >= 10 && q.rms_uv >= lim.flat_uv) {  // railing: the extreme value held
      float lo = x[c], hi = x[c];
      for (std::size_t i = 0; i < n; ++i) {
        lo = std::min(lo, x[i * nc + c]);
        hi = std::max(hi, x[i * nc + c]);
      }
      std::size_t at_lo = 0, at_hi = 0;
      for (std::size_t i = 0; i < n; ++i) {
        at_lo += x[i * nc + c] == lo;
        at_hi += x[i * nc + c] == hi;
      }
      if (static_cast<double>(std::max(at_lo, at_hi)) >= 0.01 * static_cast<double>(n)) worsen(Quality::kBad, "railing");
    }
    if (eeg[c] && q.quality != Quality::kBad) eeg_rms.push_back(q.rms_uv);
    out.channels.push_back(q);
  }
  // RMS against the montage's median EEG channel
  if (eeg_rms.size() >= 3) {
    std::nth_element(eeg_rms.begin(), eeg_rms.begin() + static_cast<std::ptrdiff_t>(eeg_rms.size() / 2), eeg_rms.end());
    const double median = eeg_rms[eeg_rms.size() / 2];
    for (std::size_t c = 0; c < nc && median > 0; ++c) {
      ChannelQuality& q = out.channels[c];
      if (!eeg[c] || q.quality == Quality::kBad) continue;
      const double ratio = q.rms_uv / median;
      char buf[64];
      std::snprintf(buf, sizeof buf, "RMS %.2gx the montage's", ratio);
      const Quality k = ratio > 10 || ratio < 0.05 ? Quality::kBad : ratio > 4 || ratio < 0.2 ? Quality::kFair : Quality::kGood;
      if (static_cast<int>(k) > static_cast<int>(q.quality)) {
        q.quality = k;
        q.reason = buf;
      }
    }
  }
  std::string bad, fair;
  for (std::size_t c = 0; c < nc; ++c) {
    const ChannelQuality& q = out.channels[c];
    const std::string item = labels[c].substr(0, 16) + " " + q.reason;
    if (q.quality == Quality::kBad && eeg[c]) bad += (bad.empty() ? "" : ", ") + item;
    else if (q.quality != Quality::kGood) fair += (fair.empty() ? "" : ", ") + item;
  }
  out.go = bad.empty();
  out.summary = out.go ? "go" : "no go: " + bad;
  if (!fair.empty()) out.summary += "; fair: " + fair;
  return out;
}

}  // namespace sabci::eeg
