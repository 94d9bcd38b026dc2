name: x
force: {vector: [1, 2, 3}
runs:
  - name: a
    platform: {home: [0, 0, 1,
      0, 0, 0]
