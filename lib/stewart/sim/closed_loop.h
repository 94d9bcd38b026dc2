// The closed loop of doc/model.md, one sample at a time: measure y_k at t_k;
// predict the filter from t_{k−1} (skipped at k = 0); update with y_k; compute
// u_k = u₀ + K(x̂₁₂ − χ_ref) + u_ff; hold u_k while CVODE advances the plant
// to t_{k+1}. Samples are streamed to a sink, so memory does not grow with
// the duration.
#pragma once

#include <atomic>
#include <limits>
#include <string>

#include "stewart/model/status.h"
#include "stewart/sim/scenario.h"

namespace stewart {

/// One sample of a run: the truth, the measurement, the estimate and the input.
struct Sample {
  long index = 0;
  double t = 0;            // s
  Vector12d chi;           // true [q; q̇] at t_k
  Vector9d y;              // measurement at t_k
  Vector18d x_hat;         // filter estimate after the update at t_k
  Matrix18d P;             // filter covariance after the update
  double nis = 0;          // normalised innovation squared of the update
  /// Hypothesis probabilities [no force, force] after the update (mh-ekf);
  /// NaN for the ekf.
  Eigen::Vector2d mode_probability{std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::quiet_NaN()};
  Vector6d u;              // leg forces applied over [t_k, t_k+1), N
  Vector6d u_ff;           // their feedforward part, N
  Vector3d f;              // true external force f(t_k) (zero while off), N; a step holds
                           // it over [t_k, t_k+1), a ramp, oscillation or CSV profile
                           // varies within the sample (the plant integrates f(t))
  Vector3d r;              // true force point at t_k, m
  Vector6d q_ref;          // reference pose the controller tracks at t_k (home: hold)
  bool saturated = false;  // some leg's command was clipped to actuator.force_limit
};

/// Receives every sample as the run goes.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void OnSample(const Sample& sample) = 0;
};

/// Outcome of RunClosedLoop.
struct ClosedLoopResult {
  /// ok (its time the last sample's), or what stopped the run (model/status.h).
  Status status;
  long samples = 0;                 // samples delivered to the sink
  long saturated_samples = 0;       // samples whose u was clipped by the force limit
  IntegratorCounters counters;      // of the plant's integrator
};

/// Runs `config` (validated first: throws InvalidParameter) from its initial
/// state (default: home at rest) over samples k = 0 … N,
/// N = ⌊duration / sample_period⌋ (t_N ≤ duration;
/// a ratio within 1e-9 of an integer counts as that integer), delivering each to
/// `sink` (may be null). Numerical failures are returned in the status. When
/// `cancel` is non-null and becomes true, the run stops at the next sample
/// with reason kInterrupted.
ClosedLoopResult RunClosedLoop(const ScenarioConfig& config, SampleSink* sink,
                               const std::atomic<bool>* cancel = nullptr);

/// Number of samples RunClosedLoop delivers for `config` (N + 1 for t_0 … t_N).
long CountSamples(const ScenarioConfig& config);

}  // namespace stewart
