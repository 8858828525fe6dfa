# An unskilled participant: almost no ERD; decoders should be near chance.
name: unskilled
motor_imagery: {erd_depth: 0.05, consistency: 0.3, erd_onset_s: 0.5}
rhythms: {mu_hz: 10, beta_hz: 20, alpha_hz: 10, background_uv: 11, mu_uv: 6, beta_uv: 3, alpha_uv: 14}
p300: {amplitude_uv: 7, latency_ms: 330, width_ms: 90, jitter_ms: 25}
artefacts: {blink_rate_hz: 0.2, blink_uv: 130, emg_rate_hz: 0.08, emg_uv: 18, line_hz: 60, line_uv: 3, drift_uv: 20}
