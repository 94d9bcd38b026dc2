name: x
monitor: {angle_chart_margin: 0.3, min_joint_height: -.inf, min_conditioning: 0.02}
sweep:
  monitor.min_conditioning: [0, 0.5, 1]
