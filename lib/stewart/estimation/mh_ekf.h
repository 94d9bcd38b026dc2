// The multiple-hypothesis EKF the paper proposes in §5.3 (doc/model.md
// "Multiple hypotheses"): H0 "no force" (the 12 motion states, f ≡ 0) and
// H1 "force" (the paper's 18 states), run as a MultipleModelFilter
// (estimation/multiple_model.h) in the common 18-state space [q; q̇; f; r],
// by default with sequence pruning (Eriksson & Isaksson 1996).
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "stewart/estimation/estimator.h"
#include "stewart/estimation/multiple_model.h"
#include "stewart/common/small_cholesky.h"

namespace stewart {

using Matrix6x12d = Mat<double, 6, 12>;

/// H0's model: the motion states χ = [q; q̇] (12) with f ≡ 0, measured
/// through the six leg lengths. The same equations and operations as the
/// 18-state PlatformFilterModel with f = 0 (its motion block).
class MotionFilterModel {
 public:
  static constexpr int kStates = state::kPlantSize;  // 12
  static constexpr int kMeasurements = kLegs;        // 6
  static constexpr std::array<int, 6> kMeasuredStates = {0, 1, 2, 3, 4, 5};
  using Input = Vector6d;

  explicit MotionFilterModel(const PlatformModel& model, int prediction_substeps = 1);

  /// χ⁻ by RK4 of χ̇(χ, u, f = 0) and Φ = I + (I + M/2 + M²/6) M, M = ∂χ̇/∂χ Δt.
  Vector12d Predict(const Vector12d& x, const Vector6d& u, double dt, Matrix12d* Phi) const;
  /// l(q) (6, m) and H = [∂l/∂q 0].
  Vector6d Measure(const Vector12d& x, Matrix6x12d* H) const;
  /// Stores each prediction with Φ in `shared` for H1 (ZeroForcePrediction;
  /// ∂χ̇/∂x then evaluated at its next_point, which leaves ∂χ̇/∂χ as it is).
  void set_shared_prediction(std::shared_ptr<ZeroForcePrediction> shared) {
    shared_ = std::move(shared);
  }

 private:
  PlatformModel model_;
  int substeps_;
  std::shared_ptr<ZeroForcePrediction> shared_;
};

using MotionEkf = ExtendedKalmanFilter<MotionFilterModel>;

/// H0 on its own, from y0 as MakePlatformEkf starts the EKF (home, at rest,
/// the motion block of P₀, Q and R). Throws InvalidParameter.
MotionEkf MakeMotionEkf(const PlatformModel& model, const EstimatorOptions& estimator,
                        const SensorOptions& sensors);

/// log N(ν; 0, S) = −½ (νᵀS⁻¹ν + log det S + m log 2π) from S's Cholesky
/// factor; −∞ when S is not positive definite or anything is non-finite.
template <int m>
double LogGaussian(const Eigen::Matrix<double, m, 1>& nu, const Eigen::Matrix<double, m, m>& S) {
  // The loop Cholesky of common/small_cholesky.h (Eigen::LLT's verdict, half
  // its instructions at m = 6; issue #16).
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
  double nis_ = 0;
};

}  // namespace stewart
