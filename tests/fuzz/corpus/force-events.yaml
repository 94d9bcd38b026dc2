name: events
duration: 3
force:
  ramp: 0.1
  oscillation: {amplitude: [0, 0, 0.5], frequency: 2, phase: 0.3}
  events:
    - {vector: [0, 0, 5], on: 0.5, off: 1.0, point: [0.1, 0, 0]}
    - {vector: [2, 0, 0], on: 1.5, off: null, ramp: 0.05}
initial: {pose: [0, 0, 1.01, 0, 0, 0], twist: [0, 0, 0, 0.1, 0, 0], filter_from_truth: true}
