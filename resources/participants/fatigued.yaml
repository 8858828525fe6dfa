# Mental fatigue over trial repetitions (paper section 3.6): the P300 loses 12 % of its
# amplitude and gains 25 ms of latency per run.
name: fatigued
motor_imagery: {erd_depth: 0.5, consistency: 0.8, erd_onset_s: 0.5}
rhythms: {mu_hz: 11, beta_hz: 22, alpha_hz: 10, background_uv: 10, mu_uv: 8, beta_uv: 4, alpha_uv: 12}
p300: {amplitude_uv: 10, latency_ms: 300, width_ms: 90, jitter_ms: 15,
       fatigue_amplitude_per_repetition: 0.12, fatigue_latency_ms_per_repetition: 25}
artefacts: {blink_rate_hz: 0.15, blink_uv: 120, emg_rate_hz: 0.05, emg_uv: 15, line_hz: 60, line_uv: 2, drift_uv: 15}
