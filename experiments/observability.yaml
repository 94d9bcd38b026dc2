# Table 1 of the paper (section 5.3): `stewart-run analyze experiments/observability.yaml`
# linearises the platform at home with u = u0 and prints the rank each block
# row H, HA, HA^2 adds, with the point r = (0.1, 0, 0) m observed, unobserved
# and only its x component observed, for f = 0 and the paper's f.
name: observability
force:
  vector: [1, -0.5, 7]
  point: {path: fixed, position: [0.1, 0, 0]}
