# The simulated rig with timing sensors (docs/timing.md): a photodiode on the participant screen's
# patch into AUX1 and the sound card's output into AUX2 of the simulated amplifier, with the lags
# below, so that what `sabci-cli timing` measures can be checked against what was set: the
# stimulus's light in the EEG's time base display_lag + amplifier_delay = 70 ms after the flip,
# the beep's sound audio_lag + amplifier_delay = 80 ms after it was sent.
name: Simulated rig with timing sensors
eeg: sim                    # sim | file:PATH | lsl:STREAM_NAME
robot: sim                  # sim | dynamixel:/dev/ttyUSB0@1000000
camera: sim                 # sim | v4l2:0 | file:PATH
sim_profile: default        # resources/participants/NAME.yaml, for eeg: sim
seed: 1
participant_screen: 0       # screen index of the stimulus window
urdf: robot/ax18a_arm.urdf  # relative to this file, or to resources/
# The paper's 19-channel cap (section 3.2), then the amplifier's two AUX inputs (never features).
montage: [FP1, FP2, F3, F4, C3, C4, P3, P4, O1, O2, F7, F8, T3, T4, T5, T6, Cz, Fz, Pz, AUX1, AUX2]
sensors:
  photodiode: {channel: AUX1, polarity: positive}   # rises when the patch turns white
  audio: {channel: AUX2, polarity: positive}        # the beep's waveform (rectified by timing)
  patch: {size_px: 48, corner: bottom-left, frames: 3}  # white on each stimulus onset's frame, then black
  simulated:                # the simulated rig only (eeg: sim)
    display_lag_ms: 20      # flip -> light, mean
    display_jitter_ms: 2    # its SD, drawn per flash
    audio_lag_ms: 30        # sent -> sound
    amplifier_delay_ms: 50  # every channel of the amplifier
    refresh_hz: 60          # the simulated display's vertical blanks
servos:
  J0: {id: 1}   # base rotation
  J2: {id: 2}   # shoulder pitch
  J3: {id: 3}   # elbow pitch
  J4: {id: 4}   # wrist rotation
  J5: {id: 5}   # gripper
vision:
  calibration: vision/sim_camera.yaml
  sim_camera: paper
  sees_robot: false
