# The paper's first experiment (section 6.2, doc/model.md "Scenarios"): the platform
# starts at home and the force f = (1, -0.5, 7) N acts at r = (0.1, 0, 0) m
# for 2 s (2 s <= t < 4 s). Every other number is a default of the program.
#
#   without-feedforward -> Figure 6 (positions without feedforward)
#   with-feedforward    -> Figure 7 (positions), Figure 8 (true and estimated
#                          forces), Figure 9 (true and estimated velocities)
name: step
duration: 8.0
force:
  vector: [1, -0.5, 7]
  on: 2.0
  off: 4.0
  point: {path: fixed, position: [0.1, 0, 0]}
runs:
  - {name: without-feedforward, controller: {feedforward: false}}
  - {name: with-feedforward, controller: {feedforward: true}}
