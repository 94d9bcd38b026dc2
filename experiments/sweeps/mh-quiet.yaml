# 60 s without force, 20 seeds, both estimators: false alarms of the
# multiple-hypothesis EKF (its force hypothesis entered while no force acts).
name: mh-quiet
duration: 60.0
force: {vector: [0, 0, 0], on: 0.0, off: null}
output: {every: 100}
sweep:
  estimator.kind: [ekf, mh-ekf]
  seed: {count: 20}
