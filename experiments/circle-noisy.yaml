# The paper's sensor-noise experiment (section 6.5): the circle experiment with
# 50 mm of zero-mean Gaussian noise on the force-point measurement, in the
# truth and in the filter's measurement covariance.
#
#   -> Figure 13 (force estimates and the noisy point measurement),
#      Figure 14 (position following error), Figure 15 (velocity estimation error)
name: circle-noisy
duration: 10.0
controller: {feedforward: true}
sensors: {point_std: 0.05}
force:
  vector: [1, -0.5, 7]
  on: 1.0
  off: null
  point: {path: circle, radius: 0.4, period: 2.0, phase: 0}
