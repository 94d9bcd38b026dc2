# Following a motion (doc/model.md "Force profiles, initial state, reference
# trajectories"): a 1 cm sinusoid in z and a 0.05 rad one in θx at 0.5 Hz,
# with the paper's force step (2 s <= t < 4 s) on top. Phases of π/2 start the
# reference at its top, at rest, where the platform starts too. Without the
# reference feedforward the error is about 0.69 of the amplitude at 0.5 Hz
# (the linear closed loop's, doc/model.md); with it the error is what the
# force step leaves. Figure: results/figures/tracking.png.
name: tracking
duration: 10.0
reference:
  path: sinusoid
  amplitude: [0, 0, 0.01, 0.05, 0, 0]
  phase: [0, 0, 1.5707963267948966, 1.5707963267948966, 0, 0]
  frequency: 0.5
initial:
  pose: [0, 0, 1.01, 0.05, 0, 0]
  filter_from_truth: true
runs:
  - {name: without-reference-feedforward}
  - {name: with-reference-feedforward, controller: {reference_feedforward: true}}
