# Monte Carlo of the multiple-hypothesis EKF on the paper's step (force on at
# 2 s, off at 4 s), 50 seeds: the NEES of the motion states against the 95 %
# chi-square band, detection delays and false alarms
# (scripts/mh_consistency.py; doc/model.md "Multiple hypotheses").
name: mh-consistency
duration: 8.0
estimator: {kind: mh-ekf}
force:
  vector: [1, -0.5, 7]
  on: 2.0
  off: 4.0
  point: {path: fixed, position: [0.1, 0, 0]}
output: {every: 5}
sweep:
  seed: {count: 50}
