name: x
runs:
  - {name: a, controller: {poles: [-2, -3]}
  - {name: b}
force:
  events:
    - {vector: [1, 0, 0], on: 1, off: 2
