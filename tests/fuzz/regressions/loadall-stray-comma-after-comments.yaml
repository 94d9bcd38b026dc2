# The paper's varying-force-location experiment (section 6.4): the same force
# from t = 1 s on, its point moving on a 0.4 m circle about the platform
# origin, counter-clockwise seen from +z, 2 s per turn; feedforwardion experiment (section 6.4): the same force
# from t = 1 s on, its point moving on a 0.4 m circle about the platform
# origin, counter-clockwise seen from +z, 2 s per turn; feedforward on.
#
#   -> Figure 10 (varying force and point: true and estimated),
#      Figure 11 (position following error), Figure 12 (velocity estimation error)
, ph#se: 0}
