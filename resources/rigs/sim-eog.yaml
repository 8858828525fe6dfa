# The simulated rig with EOG electrodes: the paper's cap and HEOG/VEOG, to rehearse the artefact
# gate (a participant whose eyes follow the cue: --sim-profile eyes-only).
name: Simulated rig with EOG
eeg: sim                    # sim | file:PATH (EDF, BDF, GDF, .dat; X.xdf or X.xdf#STREAM) | lsl:STREAM_NAME
robot: sim                  # sim | dynamixel:/dev/ttyUSB0@1000000
camera: sim                 # sim | v4l2:0 | file:PATH (video, image or folder)
# record: [lsl:type=Markers] # other LSL streams into the run's XDF, with their clock offsets (real time)
sim_profile: default        # resources/participants/NAME.yaml, for eeg: sim
seed: 1
participant_screen: 0       # screen index of the stimulus window
urdf: robot/ax18a_arm.urdf  # relative to this file, or to resources/
# The paper's 19-channel cap (section 3.2), then the horizontal and vertical EOG (the artefact gate
# regresses them out of the EEG and never uses them as features: docs/decoding.md), in recording order.
montage: [FP1, FP2, F3, F4, C3, C4, P3, P4, O1, O2, F7, F8, T3, T4, T5, T6, Cz, Fz, Pz, HEOG, VEOG]
# URDF joint -> Dynamixel ID; ticks = 512 + direction * (angle_deg + offset_deg) / (300/1024)
servos:
  J0: {id: 1}   # base rotation
  J2: {id: 2}   # shoulder pitch
  J3: {id: 3}   # elbow pitch
  J4: {id: 4}   # wrist rotation
  J5: {id: 5}   # gripper
# Vision: the camera's calibration (OpenCV YAML from cv::calibrateCamera), the simulated
# camera's pose (overhead | paper | tilt45 | side), and colour thresholds to override the
# defaults, e.g.  thresholds: {red: {h: [172, 7], s_min: 120, v_min: 60}}
vision:
  calibration: vision/sim_camera.yaml
  sim_camera: paper
  sees_robot: false         # true: the camera has the arm in view (the participant's robot pane shows it live)
