// The sensors' noise, resolution, delay and measured point axes: the truth
// (sim/sensors.h) measures with them, and the filter (estimation/) builds
// its R from them (doc/model.md "Sampling, plant and noise").
#pragma once

#include <array>

namespace stewart {

/// The sensors: the truth adds N(0, σ²) to each measured channel; the
/// filter's R = diag(σ_l² + res²/12 ×6, σ_r² ×3) uses the values it
/// believes (estimator.sensors.*, by default these), each σ floored at
/// kMinFilterSensorStd.
struct SensorOptions {
  double leg_length_std = 1e-5;  // σ_l, m, each of the six leg lengths
  double point_std = 1e-3;       // σ_r, m, each coordinate of the force point
  /// Encoder quantum (m): the truth reports res·round((l + noise)/res); 0:
  /// none. As the filter believes it (BelievedSensors), R's leg entries gain
  /// res²/12 (CalcMeasurementNoiseCovariance).
  double leg_length_resolution = 0.0;
  /// Measurement delay in whole samples: y_k is the measurement of t_{k−d}
  /// (the first d samples repeat y₀). As the filter believes it, it is
  /// compensated (estimation/latency_compensation.h).
  int delay = 0;
  /// Which coordinates (x, y, z) of the force point are measured; an
  /// unmeasured one is NaN in y and left out of the filter's update.
  std::array<bool, 3> point_axes{true, true, true};

  /// Throws InvalidParameter ("sensors.leg_length_std", "sensors.point_std",
  /// "sensors.leg_length_resolution", "sensors.delay") for a negative or
  /// non-finite std or resolution, or a negative delay. Zero is allowed (a
  /// noiseless, exact, immediate truth).
  void Validate() const;
};

/// Floor (m) on the sensor std the filter assumes: a noiseless sensor (σ = 0)
/// would make R singular, and S = HP⁻Hᵀ + R with it whenever P⁻ is nearly
/// singular in the measured directions. 1e-9 m is far below any realistic
/// sensor yet keeps R's condition number ≤ (1e-3/1e-9)² = 1e12 for the defaults.
inline constexpr double kMinFilterSensorStd = 1e-9;

}  // namespace stewart
