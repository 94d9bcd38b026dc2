name: mh
duration: 0.5
estimator:
  kind: mh-ekf
  unmeasured_point_std: 0.4
  mh: {onset_rate: 0.1, release_rate: 0.2, onset_force_std: 10, onset_lag: 0.003, mixing: prune}
sensors:
  point_axes: [x, z]
runs:
  - {name: none, sensors: {point_axes: []}}
  - {name: imm, estimator: {mh: {mixing: imm}}}
sweep:
  sensors.point_axes: [[x, y, z], [y], []]
