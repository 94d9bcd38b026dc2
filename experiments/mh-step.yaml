# The paper's step (experiments/step.yaml: f = (1, -0.5, 7) N at r = (0.1, 0, 0) m
# for 2 s <= t < 4 s, feedforward on, sigma_r = 1 mm) with the paper's EKF and
# the multiple-hypothesis EKF (doc/model.md "Multiple hypotheses"), with the
# point measured on every axis, on x only, and not at all (Table 1's columns).
name: mh-step
duration: 8.0
force:
  vector: [1, -0.5, 7]
  on: 2.0
  off: 4.0
  point: {path: fixed, position: [0.1, 0, 0]}
runs:
  - {name: ekf-xyz, estimator: {kind: ekf}}
  - {name: mh-ekf-xyz, estimator: {kind: mh-ekf}}
  - {name: ekf-x, estimator: {kind: ekf}, sensors: {point_axes: [x]}}
  - {name: mh-ekf-x, estimator: {kind: mh-ekf}, sensors: {point_axes: [x]}}
  - {name: ekf-none, estimator: {kind: ekf}, sensors: {point_axes: []}}
  - {name: mh-ekf-none, estimator: {kind: mh-ekf}, sensors: {point_axes: []}}
