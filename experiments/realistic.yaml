# A real study: the paper's step on a platform the model does not match,
# measured and driven by real hardware (doc/model.md "The filter's beliefs
# about its sensors", "Divergence and consistency", "Integral action").
#   model error   the controller and the filter believe a platform 3 % heavier,
#                 with 10 % more inertia and both joint circles 2 mm wider;
#   sensors       0.1 mm leg encoders (after the 10 µm noise), 2 ms latency;
#   actuators     a 5 ms first-order lag of every leg force.
# The filter is told its sensors and actuators (estimator.sensors.* and
# estimator.actuator.* default to the true values), not the model error; the
# mh-ekf estimates the wrench it leaves as a bias force (estimator.bias).
# Four runs: ekf and mh-ekf, each without and with integral action.
name: realistic
duration: 12.0
force:
  vector: [1, -0.5, 7]
  on: 2.0
  off: 4.0
  point: {path: fixed, position: [0.1, 0, 0]}
design:
  mass: 1.545
  inertia: [0.308, 0.308, 0.616]
  base_radius: 0.602
  platform_radius: 0.402
sensors:
  leg_length_resolution: 1.0e-4
  delay: 2
actuator:
  time_constant: 0.005
metrics:
  steady_from: 9.0
runs:
  - {name: ekf, estimator: {kind: ekf}}
  - {name: ekf-integral, estimator: {kind: ekf}, controller: {integral: true}}
  - {name: mh-ekf, estimator: {kind: mh-ekf, bias: {process_std: 1.0e-5}}}
  - {name: mh-ekf-integral, estimator: {kind: mh-ekf, bias: {process_std: 1.0e-5}},
     controller: {integral: true}}
