name: anchors
platform: &p {mass: 2.0, inertia: &i [0.3, 0.3, 0.6]}
force: &f
  vector: &v [0, 0, 3]
  on: 1.0
  off: .inf
runs:
  - {name: a, platform: *p}
  - {name: b, force: *f, platform: {inertia: *i}}
  - name: c
    <<: *p
  - {name: &n d, force: {vector: *v}}
sweep:
  force.vector: [*v, [0, 0, 1]]
