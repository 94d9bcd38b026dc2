# Measurement-delay sweep: the step experiment with feedforward, every
# measurement d samples old (sensors.delay, 1 sample = 1 ms), with the filter
# not told (it fuses y_k as if of t_k) and told (it fuses y_k as of t_(k-d)
# and re-predicts to t_k, doc/model.md "The filter's beliefs about its
# sensors"). Run by scripts/sweeps.
name: sensor-delay
duration: 8.0
runs:
  - {name: not-told, estimator: {sensors: {delay: 0}}}
  - {name: told}
sweep:
  sensors.delay: [0, 1, 2, 5, 10, 20, 50, 100, 200]
