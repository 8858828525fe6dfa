#pragma once
// A synthetic participant for rehearsing whole studies (issue: "the simulated participant").
// Per electrode site: a 1/f background (a sum of AR(1) processes), posterior alpha and
// sensorimotor mu and beta (white noise through resonators at the profile's individual
// frequencies), the P300 after each stimulus, all mixed by volume conduction (a Gaussian
// spatial kernel); then artefacts: blinks at Fp1/Fp2, EMG bursts at temporal sites, mains
// line noise and slow drift. Motor imagery is an event-related desynchronisation of mu and
// beta over the contralateral sensorimotor cortex (left hand -> C4, right hand -> C3, rest
// none) starting erd_onset_s after the cue. The source-level depth is calibrated on the
// model's own spectra so that the mu-band power measured at C3/C4 drops by the profile's
// erd_depth. Deterministic for a seed; paced by the clock through read().
#include <array>
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "sabci/common/vocabulary.hpp"
#include "sabci/eeg/eeg_source.hpp"
#include "sabci/eeg/participant_profile.hpp"

namespace sabci::eeg {

using Intent = MiClass;  // what the simulated participant imagines

// The simulated amplifier's timing sensors and lags (rig `sensors:`, docs/timing.md): a
// photodiode channel lit by each flash after the display's lag (and a jitter drawn per flash), an
// audio channel carrying each beep's tone after the sound card's lag, and every channel of the
// amplifier late by its delay: sample n holds what happened at n / fs - amplifier_delay_s.
struct SimulatedSensors {
  int photodiode = -1, audio = -1;  // channel indexes (-1: none)
  int photodiode_polarity = 1, audio_polarity = 1;
  double display_lag_s = 0, display_jitter_s = 0, audio_lag_s = 0, amplifier_delay_s = 0;
  double flash_s = 0.05;                   // how long the patch stays white (its frames / refresh)
  double light_uv = 2000, tone_uv = 800;   // a photodiode's mV, a line-level tone through a divider
  double tone_hz = 220;                    // below the amplifier's Nyquist frequency
};

class SimulatedParticipant final : public EegSource {
 public:
  SimulatedParticipant(ParticipantProfile profile, std::vector<std::string> labels, double rate_hz = 1000.0,
                       std::uint64_t seed = 1);

  const StreamInfo& info() const override { return info_; }
  Status start(time::Nanos now) override;
  void stop() override { running_ = false; }
  Result<std::size_t> read(time::Nanos now, EegChunk& out) override;

  // From the session: the participant imagines `intent` from `onset_s` (session clock) for
  // `duration_s` (the cue when cued; the policy's choice when uncued).
  void imagine(Intent intent, double onset_s, double duration_s = 4.0);
  // A stimulus the participant attends to: a P300 follows.
  void stimulus(double onset_s);
  // The sensors (before start()); the frame with the white patch flipped at flip_s (the light
  // follows after the display's lag), the beep's sound sent out at out_s for duration_s.
  void setSensors(const SimulatedSensors& s);
  void flash(double flip_s);
  void sound(double out_s, double duration_s);
  // The trial repetition (run 1, 2, ...) for the fatigue trend.
  void setRepetition(int run) { repetition_ = run; }
  // A manipulation run (the decoder online): imagery as consistent as the profile's
  // `online_consistency`.
  void setOnline(bool online) { online_ = online; }
  int repetition() const { return repetition_; }

  // Generate `n` samples directly (benchmarks, offline datasets), continuing the stream.
  void generate(std::size_t n, EegChunk& out);
  // The calibrated source-level ERD depth (0..1) and the model's expected measured drop at C3.
  double sourceErdDepth() const { return source_depth_; }
  const ParticipantProfile& profile() const { return profile_; }

 private:
  struct Resonator {  // RBJ band-pass biquad, normalised to unit output variance for unit white input
    double b0 = 0, a1 = 0, a2 = 0, gain = 1;
    double y1 = 0, y2 = 0, x1 = 0, x2 = 0;
    double step(double x) {
      const double y = b0 * (x - x2) - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = x;
      y2 = y1;
      y1 = y;
      return gain * y;
    }
  };
  struct Window {
    double start_s, end_s;
    int side;      // -1 left hemisphere (C3, right hand), +1 right (C4, left hand), 0 none
    double depth;  // source depth for this trial
    double amplitude_uv, latency_s;  // for P300 windows
  };
  double normal();
  void sampleOnce(float* out);
  double erdGain(int site, double t) const;
  void calibrate();
  void placeCap();  // the session's mixing, gains and background (profile `shift:`)
  Resonator makeResonator(double centre_hz, double bandwidth_hz) const;

  ParticipantProfile profile_;
  StreamInfo info_;
  double rate_;
  std::size_t n_;
  std::mt19937_64 rng_, event_rng_;
  bool have_spare_ = false;
  double spare_ = 0;
  bool running_ = false;
  time::Nanos t0_{0};
  std::int64_t next_ = 0;
  int repetition_ = 1;
  bool online_ = false;
  double source_depth_ = 0;

  // per site
  std::vector<double> mix_;  // n x n, row-major, rows normalised (volume conduction)
  std::vector<std::array<double, 3>> ar_;  // background AR(1) states
  std::array<double, 3> ar_pole_{}, ar_gain_{};
  std::vector<Resonator> mu_, beta_, alpha_;
  std::vector<double> w_mu_, w_alpha_, w_p300_, w_blink_, w_emg_, w_line_;
  std::vector<double> w_left_, w_right_;  // proximity to C3 / C4 (ERD spatial extent)
  // the session's shift (profile `shift:`, from session 2): per source site its background's level,
  // per channel its gain (1 without a shift)
  std::vector<double> background_scale_, gain_;
  std::vector<double> drift_;
  double drift_pole_ = 0, drift_gain_ = 0;
  std::vector<double> src_;  // scratch
  double line_c_ = 1, line_s_ = 0, line_cos_ = 1, line_sin_ = 0;
  std::deque<Window> erd_, p300_;
  double next_blink_s_ = 0, next_emg_s_ = 0, blink_start_ = -1, emg_start_ = -1, emg_end_ = -1;
  // the eyes (profile `eyes:`): per site the horizontal EOG's spread (gaze right positive), the
  // EOG channels (0 a scalp site, 1 horizontal, 2 vertical), the gaze's planned targets
  // (time, HEOG µV) and where it is
  std::vector<double> w_heog_;
  std::vector<int> eog_;
  std::deque<std::pair<double, double>> gaze_plan_;
  double gaze_uv_ = 0, gaze_target_uv_ = 0;
  // the timing sensors: the light's and the tone's [on, off) in physical time, oldest first
  SimulatedSensors sensors_;
  std::mt19937_64 sensor_rng_;
  std::deque<std::pair<double, double>> lights_, tones_;
};

}  // namespace sabci::eeg
