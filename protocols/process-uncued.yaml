# Process-control BCI, uncued manipulation (paper section 3.4.2): the participant moves the
# effector towards the target on their own, 20 "Imagine" stimuli.
name: process-uncued
bci: process-control
baseline_s: 15
runs_per_session: 5
stimuli:
  total: 20
  classes: {IMAGINE: 20}
  order: fixed
pre_stimulus:
  cross_s: 2
stimulus_s: 4
inter_stimulus_s: [2, 4]
classify: true
home_mm: [0, 155.5, 284.3]
target_mm: [0, 300, -49]
participant_view: [stimulus, axis, robot]   # Figure 10
