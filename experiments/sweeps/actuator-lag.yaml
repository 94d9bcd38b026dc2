# Actuator-lag sweep: the step experiment with feedforward, every leg force
# behind its command by a first-order lag of time constant 1 ms … 1 s
# (actuator.time_constant), with the filter not told (it predicts with the
# command) and told (with the lag's mean force over each sample). The
# controller is not told in either. Run by scripts/sweeps.
name: actuator-lag
duration: 8.0
runs:
  - {name: not-told, estimator: {actuator: {time_constant: 0.0}}}
  - {name: told}
sweep:
  actuator.time_constant: [0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0]
