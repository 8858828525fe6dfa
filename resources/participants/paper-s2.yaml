# Shaped after the paper's S2 (process-control BCI): training 60-65 %, cued 33-45 %, uncued
# 17-37 %; P300 amplitude falling in sessions 1-2 and rising in 3, latency rising in every
# session: the paper's strongest effect, two-way latency trial F = 9.33, p = 0.0001; no
# amplitude effect.
name: paper-s2
motor_imagery: {erd_depth: 0.45, consistency: 0.6, online_consistency: 0.25, erd_onset_s: 0.5}
rhythms: {mu_hz: 11, beta_hz: 22, alpha_hz: 10, background_uv: 10, mu_uv: 8, beta_uv: 4, alpha_uv: 12}
p300: {amplitude_uv: 9, latency_ms: 320, width_ms: 90, jitter_ms: 18,
       fatigue_amplitude_per_repetition: 0.03, fatigue_latency_ms_per_repetition: 10}
sessions:
  - {fatigue_amplitude_per_repetition: 0.03}
  - {fatigue_amplitude_per_repetition: 0.03}
  - {fatigue_amplitude_per_repetition: -0.03, online_consistency: 0.35}
artefacts: {blink_rate_hz: 0.15, blink_uv: 120, emg_rate_hz: 0.05, emg_uv: 15, line_hz: 60, line_uv: 2, drift_uv: 15}
