#pragma once
// A simulated participant's profile (resources/participants/NAME.yaml): motor-imagery skill,
// individual rhythms, the P300 and its mental-fatigue trend, artefacts.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sabci::eeg {

// What changes from one session (day) to the next (`sessions:` list, session 1 first; later
// sessions keep the last entry): motor-imagery skill, and the P300's fatigue trend over the
// session's runs, whose sign may turn (the paper's S2: amplitude falling in sessions 1-2,
// rising in 3).
struct SessionProfile {
  std::optional<double> erd_depth, consistency, online_consistency;
  std::optional<double> fatigue_amplitude_per_repetition, fatigue_latency_ms_per_repetition;
};

// How the recording of a later session differs from the first's though the brain does not (issue
// 31, item 4; profile `shift:`): the cap put on again a little elsewhere, so every electrode sees
// the sources through a different mixing (the montage rotated on the head by `cap_deg` about a
// horizontal axis of random direction: 1 cm of scalp is about 6°), each channel's gain changed
// (electrode contact and impedance: a factor exp(gain_sd N(0, 1)) per channel), and the
// background's level per site (exp(background_sd N(0, 1))). Session 1 is the reference placement;
// each later session draws its own from the session's number alone (not the run's seed), so every
// run of a session has the same cap, and the runs of a session differ as before.
struct SessionShift {
  double cap_deg = 0, gain_sd = 0, background_sd = 0;
  bool any() const { return cap_deg > 0 || gain_sd > 0 || background_sd > 0; }
};

struct ParticipantProfile {
  std::string name = "default";
  // Motor imagery: event-related desynchronisation over the contralateral sensorimotor cortex.
  double erd_depth = 0.5;     // fraction of mu/beta-band power lost at C3 (RHIM) or C4 (LHIM)
  double consistency = 0.8;   // probability that a trial of imagery shows the ERD at all
  // The same in manipulation runs, with the robot and its feedback on the screen (the paper's
  // online performance is well below its training accuracy); < 0: as `consistency`.
  double online_consistency = -1;
  double erd_onset_s = 0.5;   // after the cue
  double mu_hz = 11.0, beta_hz = 22.0, alpha_hz = 10.0;  // individual reactive bands
  double background_uv = 10.0;  // 1/f background, RMS per channel
  double mu_uv = 8.0, beta_uv = 4.0, alpha_uv = 12.0;   // RMS of each rhythm at its strongest site
  // P300 after each stimulus, parietal/occipital; fatigue: over trial repetitions (runs 1..5)
  // the amplitude falls and the latency rises.
  double p300_uv = 8.0;
  double p300_latency_ms = 320.0;
  double p300_width_ms = 90.0;
  double fatigue_amplitude_per_repetition = 0.0;  // fraction of the first run's amplitude lost per run (< 0: gained)
  double fatigue_latency_ms_per_repetition = 0.0;
  double p300_jitter_ms = 20.0;  // trial-to-trial latency jitter (SD)
  // Artefacts.
  double blink_rate_hz = 0.15;
  double blink_uv = 120.0;
  double emg_rate_hz = 0.05;
  double emg_uv = 15.0;
  double line_hz = 60.0;  // the paper's lab (Mexico): 60 Hz mains
  double line_uv = 2.0;
  double drift_uv = 15.0;
  // Eyes that follow the cue (profile `eyes:`): in a trial of imagery the gaze goes to the cue's
  // side (LHIM left, RHIM right; rest: none) with probability `eyes_follow_cue`, 0.2 s after the
  // cue (a saccade's latency) in a 40 ms saccade, stays there with refixations of a quarter of the
  // shift at `refixation_hz`, and comes back 0.2 s after the cue ends. `saccade_uv`: that gaze
  // shift's horizontal EOG across the outer canthi (HEOG), about 16 µV per degree, so 80 µV for a
  // 5° shift (EOG sensitivity is reported between 5 and 20 µV/°). It spreads to the scalp as the
  // corneo-retinal dipole does (simulated_participant.cpp: about 0.4 of HEOG at F7/F8, 0.15 at
  // Fp1/F3/T3, little behind), and the rig's HEOG/VEOG channels record it.
  double eyes_follow_cue = 0.0;
  double saccade_uv = 80.0;
  double refixation_hz = 1.5;
  std::vector<SessionProfile> sessions;
  SessionShift shift;  // from session 2 on
  int session = 1;     // which session the profile is for (forSession)

  // The profile as it is in session `session` (1, 2, ...): the entry's values over the base ones.
  ParticipantProfile forSession(int session) const;
};

// `extends: NAME` starts from resources/participants/NAME.yaml (the fields given override it; a
// chain of at most 4). Throws LoadError.
ParticipantProfile loadProfile(const std::filesystem::path& file);
// resources/participants/NAME.yaml
ParticipantProfile loadProfileByName(const std::string& name);

}  // namespace sabci::eeg
