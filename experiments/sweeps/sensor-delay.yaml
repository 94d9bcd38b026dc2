# Measurement-delay sweep: the step experiment with feedforward, every
# measurement d samples old (sensors.delay, 1 sample = 1 ms; the filter is
# not told). Run by scripts/sweeps.
name: sensor-delay
duration: 8.0
# The NIS monitor off: the sweep looks for where the loop itself breaks (a
# model error can keep the NIS above the default limit while the platform
# stays under control; see README "Robustness").
monitor: {nis_limit: 1.0e300}
sweep:
  sensors.delay: [0, 1, 2, 5, 10, 20, 50, 100, 200]
