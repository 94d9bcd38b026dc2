# Actuator-lag sweep: the step experiment with feedforward, every leg force
# behind its command by a first-order lag of time constant 1 ms … 1 s
# (actuator.time_constant; the controller and the filter are not told).
# Run by scripts/sweeps.
name: actuator-lag
duration: 8.0
# The NIS monitor off: the sweep looks for where the loop itself breaks (a
# model error can keep the NIS above the default limit while the platform
# stays under control; see README "Robustness").
monitor: {nis_limit: 1.0e300}
sweep:
  actuator.time_constant: [0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0]
