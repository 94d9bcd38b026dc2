# The paper's circle (experiments/circle.yaml: the force from t = 1 s on, its
# point on a 0.4 m circle, 2 s per turn, feedforward on) with the point
# measured on every axis and on x only, by the paper's EKF and the
# multiple-hypothesis EKF (doc/model.md "Multiple hypotheses", "Unmeasured
# point axes").
name: fewer-sensors
duration: 10.0
controller: {feedforward: true}
force:
  vector: [1, -0.5, 7]
  on: 1.0
  off: null
  point: {path: circle, radius: 0.4, period: 2.0, phase: 0}
runs:
  - {name: ekf-xyz, estimator: {kind: ekf}}
  - {name: mh-ekf-xyz, estimator: {kind: mh-ekf}}
  - {name: ekf-x, estimator: {kind: ekf}, sensors: {point_axes: [x]}}
  - {name: mh-ekf-x, estimator: {kind: mh-ekf}, sensors: {point_axes: [x]}}
