# Goal-selection BCI, uncued manipulation (paper section 3.5): 15 "Imagine" stimuli; after
# each decision, before the robot acts, the participant's intended class is asked and recorded.
name: goal-uncued
bci: goal-selection
baseline_s: 15
runs_per_session: 5
stimuli:
  total: 15
  classes: {IMAGINE: 15}
  order: fixed
pre_stimulus:
  cross_s: 2
  beep_s: 1
stimulus_s: 4
inter_stimulus_s: [27, 29]
classify: true
ask_intent: true
participant_view: [stimulus, camera]   # Figure 11
