# Encoder-resolution sweep: the step experiment with feedforward, the leg
# lengths quantised to 1 µm … 3 mm after the Gaussian noise
# (sensors.leg_length_resolution; the filter still assumes σ_l = 10 µm).
# Run by scripts/sweeps.
name: encoder-resolution
duration: 8.0
# The NIS monitor off: the sweep looks for where the loop itself breaks (a
# model error can keep the NIS above the default limit while the platform
# stays under control; see README "Robustness").
monitor: {nis_limit: 1.0e300}
sweep:
  sensors.leg_length_resolution: [1.0e-6, 1.0e-5, 3.0e-5, 1.0e-4, 3.0e-4, 1.0e-3, 3.0e-3]
