name: robustness
design:
  mass: 1.6
  inertia: [0.3, 0.3, 0.6]
  platform_radius: 0.405
sensors: {leg_length_resolution: 1.0e-5, delay: 2}
actuator: {time_constant: 0.02}
controller:
  kind: lqr
  lqr:
    state_weights: [100, 100, 100, 100, 100, 100, 10, 10, 10, 10, 10, 10]
    input_weights: [1, 1, 1, 1, 1, 1]
runs:
  - {name: a, design: {mass: 1.4}}
  - {name: b, controller: {kind: pole-placement}}
sweep:
  design.mass: [1.2, 1.8]
--set design.gravity=9.8
--set runs.a.sensors.delay=3
