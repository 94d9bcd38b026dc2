// The multiple-hypothesis EKF the paper proposes in §5.3 (doc/model.md
// "Multiple hypotheses"): H0 "no force" (the 12 motion states, f ≡ 0) and
// H1 "force" (the paper's 18 states), run as a MultipleModelFilter
// (estimation/multiple_model.h) in the common 18-state space [q; q̇; f; r],
// by default with sequence pruning (Eriksson & Isaksson 1996). The filters
// of the hypotheses are estimation/mh_ekf_filters.h's.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "stewart/common/small_cholesky.h"
#include "stewart/estimation/estimator.h"
#include "stewart/estimation/mh_ekf_filters.h"
#include "stewart/estimation/multiple_model.h"

namespace stewart {

/// log N(ν; 0, S) = −½ (νᵀS⁻¹ν + log det S + m log 2π) from S's Cholesky
/// factor; −∞ when S is not positive definite or anything is non-finite.
template <int m>
double LogGaussian(const Eigen::Matrix<double, m, 1>& nu, const Eigen::Matrix<double, m, m>& S) {
  // The loop Cholesky of common/small_cholesky.h: Eigen::LLT's verdict at a
  // fraction of its cost.
  Eigen::Matrix<double, m, m> L = S;
  if (!FactorCholeskyInPlace(&L) || !nu.allFinite()) {
    return -std::numeric_limits<double>::infinity();
  }
  const double log_det = 2.0 * L.diagonal().array().log().sum();
  constexpr double kLog2Pi = 1.8378770664093454836;
  const double value = -0.5 * (InverseQuadraticForm(L, nu) + log_det + m * kLog2Pi);
  return std::isfinite(value) ? value : -std::numeric_limits<double>::infinity();
}

/// `estimator.kind: mh-ekf`.
class MhEkfEstimator : public Estimator {
 public:
  static constexpr int kNoForce = 0;
  static constexpr int kForce = 1;

  /// `initial_motion` (may be null): as for MakeEstimator.
  MhEkfEstimator(const PlatformModel& model, const EstimatorOptions& estimator,
                 const SensorOptions& sensors, const Vector9d& y0, double sample_period,
                 const Vector12d* initial_motion = nullptr);
  Status Predict(const Vector6d& u, double dt) override;
  EstimatorUpdate Update(const Vector9d& y) override;
  /// The most probable hypothesis's estimate (doc/model.md explains why not
  /// the mixture); under H0, f̂ = 0 with zero variance and r̂ is H1's (the
  /// point it was last seeded with).
  const Vector18d& estimate() const override { return x_; }
  const Matrix18d& covariance() const override { return P_; }
  EstimatorDiagnostics diagnostics() const override;
  /// With estimator.bias: the no-force hypothesis's bias estimate, or the
  /// bias the force hypothesis holds fixed, whichever is most probable.
  Vector3d bias_force() const override;

  const MultipleModelFilter<Vector6d, Vector9d>& bank() const { return bank_; }

 private:
  void Compose();

  MultipleModelFilter<Vector6d, Vector9d> bank_;
  bool biased_;
  Vector18d x_;
  Matrix18d P_;
};

}  // namespace stewart
