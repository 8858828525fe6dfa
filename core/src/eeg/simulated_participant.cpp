#include "sabci/eeg/simulated_participant.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include <Eigen/Geometry>

#include "sabci/eeg/montage.hpp"

namespace sabci::eeg {
namespace {

constexpr double kPi = std::numbers::pi;

double gauss(double angle_deg, double sigma_deg) {
  if (!std::isfinite(angle_deg)) return 0.0;
  return std::exp(-(angle_deg / sigma_deg) * (angle_deg / sigma_deg));
}

double siteAngle(const std::string& label, const char* site) { return montage::angleDeg(label, site); }

}  // namespace

SimulatedParticipant::Resonator SimulatedParticipant::makeResonator(double f0, double bw) const {
  Resonator r;
  const double w0 = 2 * kPi * f0 / rate_;
  const double alpha = std::sin(w0) / (2 * (f0 / bw));
  const double a0 = 1 + alpha;
  r.b0 = alpha / a0;
  r.a1 = -2 * std::cos(w0) / a0;
  r.a2 = (1 - alpha) / a0;
  // Unit output variance for unit-variance white input: 1 / sqrt(energy of the impulse response).
  Resonator probe = r;
  double energy = 0;
  for (int i = 0; i < 40 * static_cast<int>(rate_); ++i) {
    const double y = probe.step(i == 0 ? 1.0 : 0.0);
    energy += y * y;
  }
  r.gain = 1.0 / std::sqrt(energy);
  return r;
}

SimulatedParticipant::SimulatedParticipant(ParticipantProfile profile, std::vector<std::string> labels, double rate,
                                           std::uint64_t seed)
    : profile_(std::move(profile)), rate_(rate), n_(labels.size()), rng_(seed), event_rng_(seed * 7919 + 17), sensor_rng_(seed * 104729 + 3) {
  info_.name = "sabci simulated participant (" + profile_.name + ")";
  for (auto& l : labels) info_.labels.push_back(montage::normalise(l));
  info_.sampling_rate_hz = rate;
  const auto& L = info_.labels;

  // Volume conduction: a Gaussian kernel over the scalp, rows normalised to keep each site's variance.
  mix_.assign(n_ * n_, 0.0);
  for (std::size_t i = 0; i < n_; ++i) {
    double norm = 0;
    for (std::size_t j = 0; j < n_; ++j) {
      const double a = i == j ? 0.0 : montage::angleDeg(L[i], L[j]);
      const double w = i == j ? 1.0 : gauss(a, 22.0);
      mix_[i * n_ + j] = w;
      norm += w * w;
    }
    for (std::size_t j = 0; j < n_; ++j) mix_[i * n_ + j] /= std::sqrt(norm);
  }
  placeCap();
  // 1/f background: three AR(1) processes with corners at 1, 6 and 36 Hz, equal variance each.
  const double corners[3] = {1.0, 6.0, 36.0};
  for (int k = 0; k < 3; ++k) {
    ar_pole_[k] = std::exp(-2 * kPi * corners[k] / rate_);
    ar_gain_[k] = std::sqrt((1 - ar_pole_[k] * ar_pole_[k]) / 3.0);
  }
  ar_.assign(n_, {0, 0, 0});
  const Resonator mu = makeResonator(profile_.mu_hz, 2.0), beta = makeResonator(profile_.beta_hz, 4.0),
                  alpha = makeResonator(profile_.alpha_hz, 2.0);
  mu_.assign(n_, mu);
  beta_.assign(n_, beta);
  alpha_.assign(n_, alpha);
  std::uniform_real_distribution<double> u(0.6, 1.4);
  const double fp1 = std::max(gauss(montage::angleDeg("Fp1", "Fpz"), 30.0), 1e-6);
  for (const auto& l : L) {
    w_left_.push_back(gauss(siteAngle(l, "C3"), 25.0));
    w_right_.push_back(gauss(siteAngle(l, "C4"), 25.0));
    w_mu_.push_back(std::max(w_left_.back(), w_right_.back()));
    w_alpha_.push_back(gauss(siteAngle(l, "Oz"), 35.0));
    w_p300_.push_back(gauss(siteAngle(l, "POz"), 40.0));
    w_blink_.push_back(std::min(1.0, gauss(siteAngle(l, "Fpz"), 30.0) / fp1));
    w_emg_.push_back(std::max(gauss(siteAngle(l, "T7"), 25.0), gauss(siteAngle(l, "T8"), 25.0)));
    w_line_.push_back(u(event_rng_));
    // The corneo-retinal dipole seen on the scalp for a horizontal gaze shift, relative to the
    // HEOG across the outer canthi: about 0.4 at F7/F8 and 0.15 one step from them (Fp1/Fp2,
    // F3/F4, T3/T4), falling off behind; left sites negative for a gaze to the right (the
    // propagation factors reviewed by Croft & Barry 2000 are of this size).
    w_heog_.push_back(0.4 * (gauss(siteAngle(l, "F8"), 35.0) - gauss(siteAngle(l, "F7"), 35.0)));
    const bool eog = montage::kindOf(l) == montage::ChannelKind::kEog;
    std::string up = l;
    for (auto& ch : up) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    eog_.push_back(!eog ? 0 : up.find('V') != std::string::npos ? 2 : 1);
  }
  drift_.assign(n_, 0.0);
  drift_pole_ = std::exp(-2 * kPi * 0.05 / rate_);  // slow drift: AR(1) with a 0.05 Hz corner
  drift_gain_ = std::sqrt(1 - drift_pole_ * drift_pole_);
  src_.assign(n_, 0.0);
  if (profile_.line_hz > 0) {
    line_cos_ = std::cos(2 * kPi * profile_.line_hz / rate_);
    line_sin_ = std::sin(2 * kPi * profile_.line_hz / rate_);
  }
  calibrate();
  std::exponential_distribution<double> blink(std::max(profile_.blink_rate_hz, 1e-9)),
      emg(std::max(profile_.emg_rate_hz, 1e-9));
  next_blink_s_ = profile_.blink_rate_hz > 0 ? blink(event_rng_) : 1e300;
  next_emg_s_ = profile_.emg_rate_hz > 0 ? emg(event_rng_) : 1e300;
}

// The session's cap (ParticipantProfile::SessionShift): from session 2 on, the electrodes sit on
// the head rotated by cap_deg about a horizontal axis of a direction drawn for the session, so the
// volume-conduction kernel of each electrode is taken from where it now is to the (unmoved) source
// sites; each channel's gain and each source site's background level are drawn too. One draw per
// session number, from its own generator: the run's seed and the other streams are untouched, and
// session 1 (or a profile without a shift) is exactly the unshifted participant. The artefacts
// (blinks, EMG, the eyes, mains) keep their nominal sites; the ERD depth is calibrated on the cap
// as placed (the mu drop measured at C3 stays the profile's: the skill is the same, the geometry
// is not).
void SimulatedParticipant::placeCap() {
  background_scale_.assign(n_, 1.0);
  gain_.assign(n_, 1.0);
  const SessionShift& sh = profile_.shift;
  if (profile_.session < 2 || !sh.any()) return;
  std::mt19937_64 g(0x5e55105eULL + 1000003ULL * static_cast<std::uint64_t>(profile_.session));
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0, 2 * kPi);
  const double azimuth = u(g);
  const Eigen::Vector3d axis(std::cos(azimuth), std::sin(azimuth), 0);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(sh.cap_deg * kPi / 180.0, axis).toRotationMatrix();
  for (std::size_t i = 0; i < n_; ++i) gain_[i] = std::exp(sh.gain_sd * n(g));
  for (std::size_t j = 0; j < n_; ++j) background_scale_[j] = std::exp(sh.background_sd * n(g));
  if (sh.cap_deg <= 0) return;
  const auto& L = info_.labels;
  for (std::size_t i = 0; i < n_; ++i) {
    const auto pi = montage::position(L[i]);
    if (!pi || montage::kindOf(L[i]) != montage::ChannelKind::kEeg) continue;  // an unknown site keeps its row
    const Eigen::Vector3d at = rot * pi->normalized();
    double norm = 0;
    std::vector<double> row(n_, 0.0);
    for (std::size_t j = 0; j < n_; ++j) {
      const auto pj = montage::position(L[j]);
      if (!pj) continue;
      const double c = std::clamp(at.dot(pj->normalized()), -1.0, 1.0);
      row[j] = gauss(std::acos(c) * 180.0 / kPi, 22.0);
      norm += row[j] * row[j];
    }
    if (norm <= 0) continue;
    for (std::size_t j = 0; j < n_; ++j) mix_[i * n_ + j] = row[j] / std::sqrt(norm);
  }
}

// The source-level ERD depth that gives the profile's erd_depth as the drop of mu-band power
// measured at C3, from the model's closed-form spectra: the AR(1) background, the resonators'
// responses, and the volume-conduction weights.
void SimulatedParticipant::calibrate() {
  const auto& L = info_.labels;
  std::size_t e = n_;
  for (std::size_t i = 0; i < n_; ++i)
    if (montage::sameSite(L[i], "C3")) e = i;
  if (e == n_ || profile_.erd_depth <= 0) {
    source_depth_ = profile_.erd_depth;
    return;
  }
  const double lo = profile_.mu_hz - 2, hi = profile_.mu_hz + 2;
  auto bandFraction = [&](auto psd) {  // ∫ over the band (both signs of frequency) / 2π
    double s = 0;
    const int k = 400;
    for (int i = 0; i < k; ++i) {
      const double f = lo + (hi - lo) * (i + 0.5) / k;
      s += psd(2 * kPi * f / rate_);
    }
    return s * (2 * kPi * (hi - lo) / rate_ / k) / kPi;
  };
  auto arPsd = [&](double w) {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += ar_gain_[k] * ar_gain_[k] / (1 + ar_pole_[k] * ar_pole_[k] - 2 * ar_pole_[k] * std::cos(w));
    return s;
  };
  auto resPsd = [](const Resonator& r) {
    return [r](double w) {
      const std::complex<double> z1 = std::polar(1.0, -w), z2 = z1 * z1;
      const std::complex<double> h = r.gain * r.b0 * (1.0 - z2) / (1.0 + r.a1 * z1 + r.a2 * z2);
      return std::norm(h);
    };
  };
  const double bg = profile_.background_uv * profile_.background_uv * bandFraction(arPsd);
  const double fmu = bandFraction(resPsd(mu_[0])), fbeta = bandFraction(resPsd(beta_[0])),
               falpha = bandFraction(resPsd(alpha_[0]));
  auto power = [&](double d) {
    double p = 0;
    for (std::size_t j = 0; j < n_; ++j) {
      const double m = mix_[e * n_ + j];
      const double a = 1 - (1 - std::sqrt(1 - d)) * w_left_[j];
      const double rhythm = (std::pow(profile_.mu_uv * w_mu_[j], 2) * fmu + std::pow(profile_.beta_uv * w_mu_[j], 2) * fbeta) * a * a +
                            std::pow(profile_.alpha_uv * w_alpha_[j], 2) * falpha;
      p += m * m * (bg + rhythm);
    }
    return p;
  };
  const double rest = power(0);
  double a = 0, b = 1;
  if (1 - power(1) / rest < profile_.erd_depth) {
    source_depth_ = 1;
    return;
  }
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (a + b);
    (1 - power(m) / rest < profile_.erd_depth ? a : b) = m;
  }
  source_depth_ = 0.5 * (a + b);
}

double SimulatedParticipant::normal() {
  // Marsaglia polar method on the 64-bit Mersenne Twister: two normals per accepted pair.
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  double x, y, s;
  do {
    x = 2.0 * static_cast<double>(rng_() >> 11) * kScale - 1.0;
    y = 2.0 * static_cast<double>(rng_() >> 11) * kScale - 1.0;
    s = x * x + y * y;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = y * f;
  have_spare_ = true;
  return x * f;
}

Status SimulatedParticipant::start(time::Nanos now) {
  t0_ = now;
  running_ = true;
  return {};
}

void SimulatedParticipant::imagine(Intent intent, double onset_s, double duration_s) {
  if (intent == Intent::kRest) return;
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n(0, 1);
  const double consistency =
      online_ && profile_.online_consistency >= 0 ? profile_.online_consistency : profile_.consistency;
  const bool shows = u(event_rng_) < consistency;
  const double depth = shows ? std::clamp(source_depth_ * (1 + 0.15 * n(event_rng_)), 0.0, 1.0) : 0.0;
  erd_.push_back({onset_s, onset_s + duration_s, intent == Intent::kRightHand ? -1 : 1, depth, 0, 0});
  // the eyes go to the cue's side (drawn only for a profile whose eyes follow the cue, so other
  // profiles' streams are what they were)
  if (profile_.eyes_follow_cue > 0 && u(event_rng_) < profile_.eyes_follow_cue) {
    const double side = intent == Intent::kRightHand ? 1.0 : -1.0, shift = side * profile_.saccade_uv;
    double t = onset_s + 0.2;
    gaze_plan_.emplace_back(t, shift);
    if (profile_.refixation_hz > 0) {
      std::exponential_distribution<double> gap(profile_.refixation_hz);
      std::uniform_real_distribution<double> jitter(-0.25, 0.25);
      while ((t += gap(event_rng_)) < onset_s + duration_s) gaze_plan_.emplace_back(t, shift + jitter(event_rng_) * profile_.saccade_uv);
    }
    gaze_plan_.emplace_back(onset_s + duration_s + 0.2, 0.0);
  }
}

void SimulatedParticipant::stimulus(double onset_s) {
  std::normal_distribution<double> n(0, 1);
  const int k = std::max(0, repetition_ - 1);
  const double amp = profile_.p300_uv * std::max(0.0, 1.0 - k * profile_.fatigue_amplitude_per_repetition);
  const double lat = (profile_.p300_latency_ms + k * profile_.fatigue_latency_ms_per_repetition +
                      profile_.p300_jitter_ms * n(event_rng_)) / 1000.0;
  p300_.push_back({onset_s, onset_s + 1.0, 0, 0, amp, std::max(0.15, lat)});
}

double SimulatedParticipant::erdGain(int site, double t) const {
  double g = 1.0;
  for (const Window& w : erd_) {
    const double on = w.start_s + profile_.erd_onset_s;
    if (t < on || t > w.end_s + 0.5 || w.depth <= 0) continue;
    double env = std::min(1.0, (t - on) / 0.3);
    if (t > w.end_s) env *= 1.0 - (t - w.end_s) / 0.5;
    const double focal = std::sqrt(1.0 - w.depth * env);
    const double weight = w.side < 0 ? w_left_[site] : w_right_[site];
    g *= 1.0 - (1.0 - focal) * weight;
  }
  return g;
}

void SimulatedParticipant::setSensors(const SimulatedSensors& s) {
  sensors_ = s;
  const auto valid = [this](int c) { return c >= -1 && c < static_cast<int>(n_); };
  if (!valid(s.photodiode)) sensors_.photodiode = -1;
  if (!valid(s.audio)) sensors_.audio = -1;
}

void SimulatedParticipant::flash(double flip_s) {
  if (sensors_.photodiode < 0) return;
  double lag = sensors_.display_lag_s;
  if (sensors_.display_jitter_s > 0) lag += sensors_.display_jitter_s * std::normal_distribution<double>()(sensor_rng_);
  const double on = flip_s + std::max(lag, 0.0);
  lights_.emplace_back(on, on + sensors_.flash_s);
  if (lights_.size() > 256) lights_.pop_front();  // bounded, whatever calls it
}

void SimulatedParticipant::sound(double out_s, double duration_s) {
  if (sensors_.audio < 0 || !(duration_s > 0)) return;
  const double on = out_s + sensors_.audio_lag_s;
  tones_.emplace_back(on, on + duration_s);
  if (tones_.size() > 256) tones_.pop_front();
}

void SimulatedParticipant::sampleOnce(float* out) {
  // physical time: the amplifier's delay puts what happened at t into sample (t + delay) * fs
  const double t = time::toSeconds(t0_) + static_cast<double>(next_) / rate_ - sensors_.amplifier_delay_s;
  while (!erd_.empty() && erd_.front().end_s + 1.0 < t) erd_.pop_front();
  while (!p300_.empty() && p300_.front().end_s < t) p300_.pop_front();
  // The P300 (with a small N1) as a function of time since each stimulus.
  double erp = 0;
  for (const Window& w : p300_) {
    const double tau = t - w.start_s;
    if (tau < 0) continue;
    const double sigma = profile_.p300_width_ms / 2355.0;
    erp += w.amplitude_uv * (std::exp(-0.5 * std::pow((tau - w.latency_s) / sigma, 2)) -
                             0.35 * std::exp(-0.5 * std::pow((tau - 0.1) / 0.025, 2)));
  }
  const bool any_erd = !erd_.empty();
  for (std::size_t j = 0; j < n_; ++j) {
    double bg = 0;
    for (int k = 0; k < 3; ++k) {
      ar_[j][k] = ar_pole_[k] * ar_[j][k] + ar_gain_[k] * normal();
      bg += ar_[j][k];
    }
    double s = profile_.background_uv * background_scale_[j] * bg;
    if (w_mu_[j] > 1e-3) {
      const double rhythm = profile_.mu_uv * mu_[j].step(normal()) + profile_.beta_uv * beta_[j].step(normal());
      s += w_mu_[j] * rhythm * (any_erd ? erdGain(static_cast<int>(j), t) : 1.0);
    }
    if (w_alpha_[j] > 1e-3) s += w_alpha_[j] * profile_.alpha_uv * alpha_[j].step(normal());
    s += w_p300_[j] * erp;
    src_[j] = s;
  }
  // artefact timing
  std::uniform_real_distribution<double> u(0, 1);
  if (t >= next_blink_s_) {
    blink_start_ = t;
    next_blink_s_ = t + 0.4 - std::log(std::max(1e-12, u(event_rng_))) / profile_.blink_rate_hz;
  }
  if (t >= next_emg_s_) {
    emg_start_ = t;
    emg_end_ = t + 0.2 + 0.8 * u(event_rng_);
    next_emg_s_ = emg_end_ - std::log(std::max(1e-12, u(event_rng_))) / profile_.emg_rate_hz;
  }
  const double bt = t - blink_start_;
  const double blink = (blink_start_ >= 0 && bt < 0.3) ? profile_.blink_uv * std::pow(std::sin(kPi * bt / 0.3), 2) : 0.0;
  const bool emg = t >= emg_start_ && t < emg_end_;
  // the gaze: to each planned target in a 40 ms saccade
  while (!gaze_plan_.empty() && gaze_plan_.front().first <= t) {
    gaze_target_uv_ = gaze_plan_.front().second;
    gaze_plan_.pop_front();
  }
  if (gaze_uv_ != gaze_target_uv_) {
    const double step = std::max(profile_.saccade_uv, 1.0) / (0.04 * rate_);
    gaze_uv_ = std::abs(gaze_target_uv_ - gaze_uv_) <= step ? gaze_target_uv_
                                                             : gaze_uv_ + std::copysign(step, gaze_target_uv_ - gaze_uv_);
  }
  // mains: a rotating phasor (no sin() per sample)
  const double c = line_c_ * line_cos_ - line_s_ * line_sin_, s = line_s_ * line_cos_ + line_c_ * line_sin_;
  const double renorm = 1.0 / std::sqrt(c * c + s * s);
  line_c_ = c * renorm;
  line_s_ = s * renorm;
  for (std::size_t i = 0; i < n_; ++i) {
    double x = 0;
    const double* row = &mix_[i * n_];
    for (std::size_t j = 0; j < n_; ++j) x += row[j] * src_[j];
    if (eog_[i] != 0) x *= 0.5;  // an EOG electrode by the eye picks up half the scalp's background
    drift_[i] = drift_pole_ * drift_[i] + drift_gain_ * normal();
    x += profile_.drift_uv * drift_[i];
    x += profile_.line_uv * w_line_[i] * line_s_;
    if (blink != 0) x += blink * w_blink_[i];
    if (emg && w_emg_[i] > 0.05) x += profile_.emg_uv * w_emg_[i] * normal();
    if (gaze_uv_ != 0 && eog_[i] == 0) x += gaze_uv_ * w_heog_[i];
    if (eog_[i] == 1) x += gaze_uv_;       // HEOG: the gaze
    if (eog_[i] == 2) x += 2.0 * blink;   // VEOG: a blink twice its size at Fp1/Fp2
    out[i] = static_cast<float>(gain_[i] * x);
  }
  if (sensors_.photodiode >= 0 || sensors_.audio >= 0) {
    while (!lights_.empty() && lights_.front().second <= t) lights_.pop_front();
    while (!tones_.empty() && tones_.front().second <= t) tones_.pop_front();
    if (sensors_.photodiode >= 0) {
      const bool lit = !lights_.empty() && lights_.front().first <= t;
      out[sensors_.photodiode] =
          static_cast<float>(sensors_.photodiode_polarity * (lit ? sensors_.light_uv : 0.0) + 5.0 * normal());
    }
    if (sensors_.audio >= 0) {
      double a = 0;
      if (!tones_.empty() && tones_.front().first <= t)
        a = sensors_.tone_uv * std::sin(2 * kPi * sensors_.tone_hz * (t - tones_.front().first));
      out[sensors_.audio] = static_cast<float>(sensors_.audio_polarity * a + 5.0 * normal());
    }
  }
  ++next_;
}

void SimulatedParticipant::generate(std::size_t n, EegChunk& out) {
  if (out.data.empty()) {
    out.first_index = next_;
    out.first_time_s = time::toSeconds(t0_) + static_cast<double>(next_) / rate_;
    out.channels = n_;
  }
  const std::size_t at = out.data.size();
  out.data.resize(at + n * n_);
  for (std::size_t k = 0; k < n; ++k) sampleOnce(&out.data[at + k * n_]);
}

Result<std::size_t> SimulatedParticipant::read(time::Nanos now, EegChunk& out) {
  if (!running_) return makeError(ErrorCode::kRefused, "simulated participant not started");
  const double elapsed = time::toSeconds(now - t0_);
  const auto due = static_cast<std::int64_t>(std::floor(elapsed * rate_ + 1e-9)) + 1;  // samples 0..floor(t*fs)
  if (due <= next_) return std::size_t{0};
  const auto n = static_cast<std::size_t>(due - next_);
  generate(n, out);
  return n;
}

}  // namespace sabci::eeg
