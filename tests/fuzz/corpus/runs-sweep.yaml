name: grid
duration: 1
force: {on: 0.2, off: 0.6, point: {path: circle, radius: 0.3}}
runs:
  - {name: ff, controller: {feedforward: true}}
  - {name: noff, controller: {feedforward: false}, force: {point: {path: fixed}}}
sweep:
  seed: {count: 3}
  sensors.point_std: [0.001, 0.01]
  force.vector: [[0, 0, 1], [1, 0, 0]]
--set runs.ff.force.on=0.1
--set runs.1.name=renamed
--set sweep.controller.poles=[[-1, -2], [-3, -4]]
--set estimator.process_std={force: 1e-4, point: 0.02}
