name: tracking
initial: {pose: [0, 0, 1.01, 0.05, 0, 0]}
runs:
  - {name: hold}
  - name: sine
    reference:
      path: sinusoid
      amplitude: [0, 0, 0.01, 0.05, 0, 0]
      phase: [0, 0, 1.5707963267948966, 1.5707963267948966, 0, 0]
      frequency: 0.5
sweep:
  controller.reference_feedforward: [false, true]
