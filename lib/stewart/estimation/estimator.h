// The estimator the closed loop runs (doc/model.md "Multiple hypotheses"):
// one small interface — predict, update, estimate, covariance, diagnostics —
// behind which sit the paper's EKF (`estimator.kind: ekf`) and the
// two-hypothesis filter (`mh-ekf`, estimation/mh_ekf.h).
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "stewart/common/status.h"
#include "stewart/estimation/platform_filter.h"

namespace stewart {

/// The outcome of one estimator update.
struct EstimatorUpdate {
  /// ok, or kFilter with why the update failed (the closed loop stops the
  /// run with it, at the sample's time).
  Status status;
  /// Normalised innovation squared of the update (of the most probable
  /// hypothesis for mh-ekf), over the measured rows. NaN when it failed.
  double nis = std::numeric_limits<double>::quiet_NaN();
  /// Degrees of freedom of that NIS: the rows measured (the six legs and the
  /// measured point axes; the legs alone for mh-ekf's no-force hypothesis).
  int nis_dof = 0;
  /// m, max_i |l_i,meas − l_i(x̂⁻)|: how far the prediction missed the
  /// measured legs (the divergence monitor's quantity, doc/model.md
  /// "Divergence and consistency"). NaN when the update failed.
  double leg_innovation = std::numeric_limits<double>::quiet_NaN();
  /// The lower Cholesky factor L of the motion block of covariance() after
  /// this update (its leading 12×12, LLᵀ = P_χχ; common/small_cholesky.h),
  /// from the positive-definiteness check, for the closed loop's NEES
  /// (motion_nees.h): the ekf's is the leading block of its whole P's factor,
  /// mh-ekf's that of the most probable hypothesis (the force's whole P, or
  /// the no-force filter's P, which are the composed covariance's motion
  /// block). None when the update failed.
  std::optional<Matrix12d> motion_factor;
};

/// What an estimator tells besides its estimate.
struct EstimatorDiagnostics {
  /// Probabilities of [no force, force]; NaN for a single filter (ekf).
  Eigen::Vector2d mode_probability{std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::quiet_NaN()};
};

/// A filter of the 18-state x = [q; q̇; f; r] from y = [l₁ … l₆; r].
/// Within a sample k the caller measures y_k, calls Predict(u_{k−1}, Δt)
/// (skipped at k = 0), then Update(y_k).
class Estimator {
 public:
  virtual ~Estimator() = default;
  /// Time update with the leg forces u (N) held over dt (s). kFilter when
  /// the prediction became non-finite (the state is then left unchanged).
  virtual Status Predict(const Vector6d& u, double dt) = 0;
  /// Measurement update with y (9, m): NaN on the point axes that are not
  /// measured (sensors.point_axes). Also fails when the covariance the
  /// controller would be handed lost positive definiteness.
  virtual EstimatorUpdate Update(const Vector9d& y) = 0;
  /// x̂ (18) handed to the controller and the feedforward.
  virtual const Vector18d& estimate() const = 0;
  /// Its covariance (18×18, symmetric positive semi-definite).
  virtual const Matrix18d& covariance() const = 0;
  virtual EstimatorDiagnostics diagnostics() const = 0;
  /// N, W: the bias force at the centre of mass that the estimate holds
  /// besides the push f̂ (estimator.bias; doc/model.md "Model error and
  /// abrupt changes"), for the feedforward to cancel. Zero without a bias.
  virtual Vector3d bias_force() const { return Vector3d::Zero(); }
};

/// The estimator of `estimator.kind` at sample 0, before its first update
/// with y0 (see MakePlatformEkf). `sample_period` (s) scales the switching
/// rates of mh-ekf. `initial_motion` (12, [q; q̇]; may be null: home at
/// rest) replaces the motion part of the initial estimate
/// (initial.filter_from_truth); the covariance stays the prior's. Throws
/// InvalidParameter for bad options.
std::unique_ptr<Estimator> MakeEstimator(const PlatformModel& model,
                                         const EstimatorOptions& estimator,
                                         const SensorOptions& sensors, const Vector9d& y0,
                                         double sample_period,
                                         const Vector12d* initial_motion = nullptr);

/// Bounds the variance of each unmeasured point coordinate of the 18-state
/// covariance P by σ² (estimator.unmeasured_point_std): row and column i
/// are scaled by σ/√P_ii when P_ii > σ², i.e. P ← D P D with D diagonal
/// positive, which keeps P symmetric positive semi-definite and the
/// correlations unchanged. Returns true if P changed.
bool BoundUnmeasuredPoint(const std::array<bool, 3>& point_axes, double std_bound, Matrix18d* P);
/// Whether BoundUnmeasuredPoint would change P: an unmeasured point
/// coordinate's variance is above σ² (a NaN one is not).
bool ExceedsPointBound(const std::array<bool, 3>& point_axes, double std_bound, const Matrix18d& P);
/// The same on a platform filter's covariance (the paper's EKF or a
/// hypothesis of mh-ekf), replaced (set_covariance) only when it changes: no
/// copy of P in the common case of nothing to bound.
template <class Filter>
void BoundUnmeasuredPoint(const std::array<bool, 3>& point_axes, double std_bound, Filter* ekf) {
  if (!ExceedsPointBound(point_axes, std_bound, ekf->covariance())) return;
  Matrix18d P = ekf->covariance();
  BoundUnmeasuredPoint(point_axes, std_bound, &P);
  ekf->set_covariance(P);
}

/// The paper's EKF behind the interface; with every point axis measured,
/// exactly MakePlatformEkf's filter (the same operations, the same numbers).
class EkfEstimator : public Estimator {
 public:
  EkfEstimator(const PlatformModel& model, const EstimatorOptions& estimator,
               const SensorOptions& sensors, const Vector9d& y0,
               const Vector12d* initial_motion = nullptr);
  Status Predict(const Vector6d& u, double dt) override;
  EstimatorUpdate Update(const Vector9d& y) override;
  const Vector18d& estimate() const override { return ekf_.state(); }
  const Matrix18d& covariance() const override { return ekf_.covariance(); }
  EstimatorDiagnostics diagnostics() const override { return {}; }
  const PlatformEkf& filter() const { return ekf_; }

  /// The closed loop's account of a finished update of a platform filter
  /// (the outcome `status`, `nis` and `innovation` of its Update; `P` its
  /// covariance now; `measured_point_axes` of the point measured): the
  /// failed update, or the NIS with its degrees of freedom, the leg
  /// innovation and the factor of P's motion block, or a covariance that
  /// lost positive definiteness. Shared with mh-ekf's hypotheses.
  static EstimatorUpdate UpdateOutcome(const Status& status, double nis, const Vector9d& innovation,
                                       int measured_point_axes, const Matrix18d& P);
  /// The status of a prediction that became non-finite. Shared with mh-ekf.
  static Status PredictionFailure();

 private:
  PlatformEkf ekf_;
  std::array<bool, 3> point_axes_;
  double point_bound_;
};

}  // namespace stewart
