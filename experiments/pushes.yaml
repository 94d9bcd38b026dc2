# Three pushes in a row, each ramped (doc/model.md "Force profiles, initial
# state, reference trajectories"): a vertical push near the edge, a sideways
# push high on the platform with a slower ramp, and a push back down on the
# other side. The filter has to find each force and its point anew, and the
# feedforward follows it. Figure: results/figures/pushes.png.
name: pushes
duration: 10.0
force:
  ramp: 0.2
  events:
    - {vector: [0, 0, 5], on: 1.0, off: 3.0, point: [0.1, 0, 0]}
    - {vector: [2, -1, 0], on: 4.0, off: 5.5, point: [0, 0.2, 0.05], ramp: 0.5}
    - {vector: [-1, 0.5, 4], on: 6.5, off: 8.5, point: [-0.1, 0.1, 0]}
runs:
  - {name: ekf}
