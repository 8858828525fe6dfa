# Shaped after the paper's S1 (process-control BCI; Results, Figures 13, 15-16, Tables III-V):
# the weakest motor imagery (training 63-65 %, cued 18-29 %, uncued 0-17 %); P300 amplitude
# falling over the runs of every session, latency rising in sessions 1 and 3 and falling in 2;
# a significant two-way latency trial effect (F = 3.69, p = 0.015), no amplitude effect.
name: paper-s1
motor_imagery: {erd_depth: 0.5, consistency: 0.75, online_consistency: 0.0, erd_onset_s: 0.5}
rhythms: {mu_hz: 11, beta_hz: 22, alpha_hz: 10, background_uv: 10, mu_uv: 8, beta_uv: 4, alpha_uv: 12}
p300: {amplitude_uv: 9, latency_ms: 330, width_ms: 90, jitter_ms: 20,
       fatigue_amplitude_per_repetition: 0.02, fatigue_latency_ms_per_repetition: 6}
sessions:
  - {fatigue_latency_ms_per_repetition: 25}
  - {fatigue_latency_ms_per_repetition: -5, online_consistency: 0.1}
  - {fatigue_latency_ms_per_repetition: 25, online_consistency: 0.15}
artefacts: {blink_rate_hz: 0.15, blink_uv: 120, emg_rate_hz: 0.05, emg_uv: 15, line_hz: 60, line_uv: 2, drift_uv: 15}
