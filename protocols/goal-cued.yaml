# Goal-selection BCI, cued manipulation (paper section 3.5): RHIM -> place the disk on the
# right target, LHIM -> left target, REST -> stay home.
name: goal-cued
bci: goal-selection
baseline_s: 15
runs_per_session: 5
stimuli:
  total: 15
  classes: {LHIM: 5, RHIM: 5, REST: 5}
  order: seeded-random
pre_stimulus:
  cross_s: 2
  beep_s: 1
stimulus_s: 4
inter_stimulus_s: [27, 29]                 # while the robot acts
classify: true
participant_view: [stimulus, camera]   # Figure 11: stimulus, the transformed camera image
