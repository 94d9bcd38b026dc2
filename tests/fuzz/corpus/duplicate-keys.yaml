name: dup
duration: 2
force: {on: 1, on: 2}
duration: 3
runs:
  - {name: x, name: y}
  - {name: x}
