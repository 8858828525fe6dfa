# A typical participant: moderate motor-imagery skill, no fatigue trend.
name: default
motor_imagery: {erd_depth: 0.5, consistency: 0.8, erd_onset_s: 0.5}
rhythms: {mu_hz: 11, beta_hz: 22, alpha_hz: 10, background_uv: 10, mu_uv: 8, beta_uv: 4, alpha_uv: 12}
p300: {amplitude_uv: 8, latency_ms: 320, width_ms: 90, jitter_ms: 20}
artefacts: {blink_rate_hz: 0.15, blink_uv: 120, emg_rate_hz: 0.05, emg_uv: 15, line_hz: 60, line_uv: 2, drift_uv: 15}
