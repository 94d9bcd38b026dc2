duration: 1e999
sample_period: -0.0
seed: 18446744073709551616
platform:
  mass: .NaN
  gravity: -.inf
  base_radius: +.5e+1
  home: [0x10, 0o7, 1_000, 1e-400, 4.9e-324, 1.7976931348623157e308]
plant: {max_steps: 99999999999999999999, rtol: .inf}
estimator: {prediction_substeps: -2147483649, initial_std: {point: -1}}
output: {every: 0}
