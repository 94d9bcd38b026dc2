# Model-error sweep: the step experiment with feedforward, the controller and
# the filter built on a design mass from -20 % to +20 % of the true 1.5 kg
# (design.mass; the plant keeps platform.mass). Run by scripts/sweeps.
name: mass-error
duration: 8.0
# The NIS monitor off: the sweep looks for where the loop itself breaks (a
# model error can keep the NIS above the default limit while the platform
# stays under control; see README "Robustness").
monitor: {nis_limit: 1.0e300}
sweep:
  design.mass: [1.2, 1.275, 1.35, 1.425, 1.5, 1.575, 1.65, 1.725, 1.8]
