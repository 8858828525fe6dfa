# No motor imagery at all, but eyes that follow the cue: in 9 of 10 imagery trials the gaze goes
# to the cue's side (5°, 80 µV of HEOG) and stays there with refixations; in rest trials it stays
# in the centre. Its imagery and rest trials differ only in eye movements, which reach the frontal
# and temporal channels (F7/F8 most). Record it on a rig with HEOG/VEOG (resources/rigs/sim-eog.yaml)
# to rehearse the artefact gate: with the gate a decoder is at chance, without it the eyes decode.
name: eyes-only
motor_imagery: {erd_depth: 0.0, consistency: 0.0, erd_onset_s: 0.5}
rhythms: {mu_hz: 11, beta_hz: 22, alpha_hz: 10, background_uv: 10, mu_uv: 8, beta_uv: 4, alpha_uv: 12}
p300: {amplitude_uv: 8, latency_ms: 320, width_ms: 90, jitter_ms: 20}
artefacts: {blink_rate_hz: 0.15, blink_uv: 120, emg_rate_hz: 0.05, emg_uv: 15, line_hz: 60, line_uv: 2, drift_uv: 15}
eyes: {follow_cue: 0.9, saccade_uv: 80, refixation_hz: 1.5}
