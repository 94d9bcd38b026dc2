# The paper's varying-force-location experiment (section 6.4): the same force
# from t = 1 s on, its point moving on a 0.4 m circle about the platform
# origin, counter-clockwise seen from +z, 2 s per turn; feedforward on.
#
#   -> Figure 10 (varying force and point: true and estimated),
#      Figure 11 (position following error), Figure 12 (velocity estimation error)
name: circle
duration: 10.0
controller: {feedforward: true}
force:
  vector: [1, -0.5, 7]
  on: 1.0
  off: null          # until the end
  point: {path: circle, radius: 0.4, period: 2.0, phase: 0}
