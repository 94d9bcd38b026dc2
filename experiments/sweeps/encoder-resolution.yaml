# Encoder-resolution sweep: the step experiment with feedforward, the leg
# lengths quantised to 1 µm … 3 mm after the Gaussian noise
# (sensors.leg_length_resolution), with the filter not told (its R stays
# σ_l²) and told (σ_l² + res²/12, doc/model.md "The filter's beliefs about
# its sensors"). Run by scripts/sweeps.
name: encoder-resolution
duration: 8.0
runs:
  - {name: not-told, estimator: {sensors: {leg_length_resolution: 0.0}}}
  - {name: told}
sweep:
  sensors.leg_length_resolution: [1.0e-6, 1.0e-5, 3.0e-5, 1.0e-4, 3.0e-4, 1.0e-3, 3.0e-3]
