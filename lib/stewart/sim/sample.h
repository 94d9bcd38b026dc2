// One sample of a closed-loop run (sim/closed_loop.h) and the sink that
// receives the samples as the run goes.
#pragma once

#include <limits>

#include "stewart/model/types.h"

namespace stewart {

/// One sample of a run: the truth, the measurement, the estimate and the input.
struct Sample {
  long index = 0;
  double t = 0;     // s
  Vector12d chi;    // true [q; q̇] at t_k
  Vector9d y;       // measurement at t_k
  Vector18d x_hat;  // filter estimate after the update at t_k
  Matrix18d P;      // filter covariance after the update
  double nis = 0;   // normalised innovation squared of the update (NaN: none)
  int nis_dof = 0;  // its degrees of freedom (the rows measured)
  /// m, max_i |l_i,meas − l_i(x̂⁻)| of the update (EstimatorUpdate::leg_innovation).
  double leg_innovation = 0;
  /// NEES of the 12 motion states, eᵀP_χχ⁻¹e with e = x̂_χ − χ
  /// (estimation/motion_nees.h), computed once by the closed loop for the
  /// metrics and the trace; NaN when P_χχ is not positive definite.
  double nees = std::numeric_limits<double>::quiet_NaN();
  /// Hypothesis probabilities [no force, force] after the update (mh-ekf);
  /// NaN for the ekf.
  Eigen::Vector2d mode_probability{std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::quiet_NaN()};
  /// The estimator's bias force at the centre of mass (N, W; zero without
  /// estimator.bias), cancelled by the feedforward with the push f̂.
  Vector3d bias = Vector3d::Zero();
  bool bias_estimated = false;  // the estimator estimates one (the trace's bias_hat)
  Vector6d u;                   // leg forces applied over [t_k, t_k+1), N
  Vector6d u_ff;                // their feedforward part, N
  Vector3d f;                   // true external force f(t_k) (zero while off), N; a step holds
                                // it over [t_k, t_k+1), a ramp, oscillation or CSV profile
                                // varies within the sample (the plant integrates f(t))
  Vector3d r;                   // true force point at t_k, m
  Vector6d q_ref;               // reference pose the controller tracks at t_k (home: hold)
  bool saturated = false;       // some leg's command was clipped to actuator.force_limit
};

/// Receives every sample as the run goes.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void OnSample(const Sample& sample) = 0;
};

}  // namespace stewart
