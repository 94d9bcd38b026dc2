# Controller-pole sweep: the step experiment with feedforward, every axis'
# closed-loop pole pair scaled from (-1, -1.5) to (-8, -12). Run by scripts/sweeps.
name: controller-poles
duration: 8.0
sweep:
  controller.poles: [[-1, -1.5], [-2, -3], [-4, -6], [-8, -12]]
