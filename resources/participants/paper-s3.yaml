# Shaped after the paper's S3 (goal-selection BCI): training 56, 58 and 78 % (improving by the
# third session), cued 40-56 %, uncued 53-67 % (the best); P300 amplitude rising in every
# session, latency rising in sessions 1 and 3, falling in 2; no test significant.
name: paper-s3
motor_imagery: {erd_depth: 0.5, consistency: 0.5, online_consistency: 0.5, erd_onset_s: 0.5}
rhythms: {mu_hz: 11, beta_hz: 22, alpha_hz: 10, background_uv: 10, mu_uv: 8, beta_uv: 4, alpha_uv: 12}
p300: {amplitude_uv: 10, latency_ms: 310, width_ms: 90, jitter_ms: 20,
       fatigue_amplitude_per_repetition: -0.03, fatigue_latency_ms_per_repetition: 1}
sessions:
  - {consistency: 0.5, fatigue_latency_ms_per_repetition: 1}
  - {consistency: 0.55, online_consistency: 0.55, fatigue_latency_ms_per_repetition: -1}
  - {consistency: 0.85, erd_depth: 0.6, online_consistency: 0.5, fatigue_latency_ms_per_repetition: 1}
artefacts: {blink_rate_hz: 0.15, blink_uv: 120, emg_rate_hz: 0.05, emg_uv: 15, line_hz: 60, line_uv: 2, drift_uv: 15}
