# A skilled participant: deep, consistent ERD in individual bands (mu 12 Hz, beta 24 Hz).
name: skilled
motor_imagery: {erd_depth: 0.7, consistency: 0.95, erd_onset_s: 0.5}
rhythms: {mu_hz: 12, beta_hz: 24, alpha_hz: 10, background_uv: 9, mu_uv: 10, beta_uv: 5, alpha_uv: 12}
p300: {amplitude_uv: 9, latency_ms: 310, width_ms: 90, jitter_ms: 15}
artefacts: {blink_rate_hz: 0.1, blink_uv: 120, emg_rate_hz: 0.02, emg_uv: 15, line_hz: 60, line_uv: 2, drift_uv: 10}
