// The sensors of the plant (doc/model.md "Sampling, plant and noise"): six leg
// encoders and the force point, each with zero-mean Gaussian noise of its own
// standard deviation, from one seeded generator.
#pragma once

#include <cstdint>
#include <deque>
#include <random>

#include "stewart/model/platform_model.h"
#include "stewart/model/sensor_options.h"

namespace stewart {

/// Noisy measurements y = [l₁ … l₆; r] (9) of the true state.
class SensorSimulator {
 public:
  /// Same seed ⇒ the same noise sequence, bit for bit. Nine standard-normal
  /// draws are taken per sample whatever the σ, so runs that differ only in
  /// a σ see the same noise, scaled.
  SensorSimulator(const PlatformModel& model, const SensorOptions& options, std::uint64_t seed);

  /// y at the true plant state χ (12) with the true force point r (m, W):
  /// the leg lengths quantised after the noise when
  /// options.leg_length_resolution > 0, and, with options.delay = d > 0, the
  /// measurement taken d calls earlier (the first d calls repeat the first).
  Vector9d Measure(const Vector12d& chi, const Vector3d& r);

 private:
  std::deque<Vector9d> pending_;  // the last delay + 1 measurements, oldest first
  PlatformModel model_;
  SensorOptions options_;
  std::mt19937_64 generator_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace stewart
