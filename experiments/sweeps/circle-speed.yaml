# Circle-speed sweep (section 6.4, extended): the circle experiment with the
# point's period from 8 s down to 0.5 s per turn. Run by scripts/sweeps.
name: circle-speed
duration: 10.0
force: {on: 1.0, off: null, point: {path: circle, radius: 0.4, period: 2.0}}
sweep:
  force.point.period: [8.0, 4.0, 2.0, 1.0, 0.5]
