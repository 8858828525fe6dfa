# Process-control BCI, cued manipulation (paper section 3.4.1): each classified stimulus
# moves the effector ±10 mm along the selected axis.
name: process-cued
bci: process-control
baseline_s: 15
runs_per_session: 3
stimuli:
  total: 15
  classes: {LHIM: 5, RHIM: 5, REST: 5}
  order: seeded-random
pre_stimulus:
  cross_s: 2
stimulus_s: 4
inter_stimulus_s: [2, 4]
classify: true
participant_view: [stimulus, axis, robot]   # Figure 10: stimulus, the axis moved along, the robot
