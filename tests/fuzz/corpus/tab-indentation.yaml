name: x
platform:
	mass: 2
  inertia: [0.28, 0.28, 0.56]
