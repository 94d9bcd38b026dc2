# Model-error sweep: the step experiment with feedforward, the controller and
# the filter built on a design mass from -20 % to +20 % of the true 1.5 kg
# (design.mass; the plant keeps platform.mass). Run by scripts/sweeps.
name: mass-error
duration: 8.0
sweep:
  design.mass: [1.2, 1.275, 1.35, 1.425, 1.5, 1.575, 1.65, 1.725, 1.8]
