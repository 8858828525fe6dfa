# Shaped after the paper's S4 (goal-selection BCI): training 73, 72 and 60 % (declining), cued
# 41-46 %, uncued 30-48 %; P300 amplitude falling in every session, latency rising in sessions
# 1-2 and falling in 3; no two-way effect significant, one-way latency at O2 (p = 0.024) and
# amplitude at Pz (p = 0.002).
name: paper-s4
motor_imagery: {erd_depth: 0.55, consistency: 0.8, online_consistency: 0.25, erd_onset_s: 0.5}
rhythms: {mu_hz: 11, beta_hz: 22, alpha_hz: 10, background_uv: 10, mu_uv: 8, beta_uv: 4, alpha_uv: 12}
p300: {amplitude_uv: 9, latency_ms: 320, width_ms: 90, jitter_ms: 20,
       fatigue_amplitude_per_repetition: 0.08, fatigue_latency_ms_per_repetition: 8}
sessions:
  - {consistency: 0.8, fatigue_latency_ms_per_repetition: 8}
  - {consistency: 0.78, online_consistency: 0.2, fatigue_latency_ms_per_repetition: 8}
  - {consistency: 0.6, online_consistency: 0.3, fatigue_latency_ms_per_repetition: -15}
artefacts: {blink_rate_hz: 0.15, blink_uv: 120, emg_rate_hz: 0.05, emg_uv: 15, line_hz: 60, line_uv: 2, drift_uv: 15}
