# Point-noise sweep (the paper's section 6.5, extended): the noisy-circle
# experiment with the force-point measurement noise σ_r from 0 to 100 mm, in
# the truth and in the filter. Run by scripts/sweeps.
name: point-noise
duration: 10.0
force: {on: 1.0, off: null, point: {path: circle, radius: 0.4, period: 2.0}}
sweep:
  sensors.point_std: [0.0, 0.005, 0.01, 0.02, 0.05, 0.1]
