# Force-process-noise sweep (the paper's trade-off of section 6.4): a larger
# per-step std of the force random walk makes the estimate settle sooner and
# the feedforward peak smaller, at the cost of noisier velocity estimates.
# The step experiment with feedforward. Run by scripts/sweeps.
name: force-process-noise
duration: 8.0
sweep:
  estimator.process_std.force: [1.0e-5, 3.0e-5, 7.0e-5, 2.0e-4, 5.0e-4, 1.0e-3]
