# Training (paper section 3.1): identical for both BCIs. EEG is recorded and analysed
# offline (r² maps -> features -> pairwise LDA).
name: training
bci: any
baseline_s: 15
runs_per_session: 5
stimuli:
  total: 30
  classes: {LHIM: 10, RHIM: 10, REST: 10}
  order: seeded-random
pre_stimulus:
  cross_s: 2          # green fixation cross
stimulus_s: 4         # red arrow right (RHIM) / left (LHIM), black screen (REST)
inter_stimulus_s: [2, 4]
classify: false
participant_view: [stimulus]   # section 3.1: the stimulus only
