// The filters of mh-ekf's hypotheses (estimation/mh_ekf.h, doc/model.md
// "Multiple hypotheses"): the generic EKF with the re-seeding a hypothesis
// needs (HypothesisFilter), H0's 12-state motion model (MotionFilterModel),
// and the one no-force prediction H0 computes for both hypotheses
// (ZeroForcePrediction, taken by H1's ForceFilterModel). The paper's EKF
// (platform_filter.h) has none of them.
#pragma once

#include <array>
#include <memory>
#include <stdexcept>
#include <utility>

#include "stewart/estimation/kalman_filter.h"
#include "stewart/estimation/platform_filter.h"
#include "stewart/estimation/quantisation_floor.h"
#include "stewart/model/platform_model.h"
#include "stewart/model/types.h"

namespace stewart {

using Matrix6x12d = Mat<double, 6, 12>;

/// ExtendedKalmanFilter with what a hypothesis re-seeded from moments needs:
/// Restart, which skips the definiteness check, and the model to configure.
template <class Model>
class HypothesisFilter : public ExtendedKalmanFilter<Model> {
  using Base = ExtendedKalmanFilter<Model>;

 public:
  using Base::Base;
  using typename Base::StateMatrix;
  using typename Base::StateVector;

  /// The filter `from` (of a model with the same states and measurements)
  /// on `model`: its estimate, covariance and noise covariances.
  template <class Other>
  HypothesisFilter(Model model, const ExtendedKalmanFilter<Other>& from)
      : Base(std::move(model), from.state(), from.covariance(), from.process_noise(),
             from.measurement_noise()) {}

  /// Replaces x and P, P symmetrised ((P + Pᵀ)/2, P itself when exactly
  /// symmetric) but neither tested for symmetry nor factorised: for a
  /// hypothesis whose seeds are positive semi-definite by construction and
  /// whose covariance is checked for definiteness after every update. A seed
  /// comes every sample; set_covariance's check would cost more than the
  /// rest of the reset. Throws std::invalid_argument if x or P is not finite.
  void Restart(const StateVector& x, const StateMatrix& P) {
    if (!P.allFinite())
      throw std::invalid_argument("ExtendedKalmanFilter: covariance is not finite");
    this->set_state(x);
    this->P_ = 0.5 * (P + P.transpose());
  }

  /// The model, to configure what does not change its equations (the known
  /// force, the shared prediction).
  Model& mutable_model() { return this->model_; }
};

/// FloorLegVariance (quantisation_floor.h) on a hypothesis filter's
/// covariance at its pose estimate (its first six states), the covariance
/// replaced (Restart) only when the floor changes it.
template <class Filter>
void FloorFilterLegVariance(const PlatformModel& model, double floor, Filter* filter) {
  if (!(floor > 0)) return;
  auto P = filter->covariance();
  if (FloorLegVariance(model, filter->state().template head<6>(), floor, &P)) {
    filter->Restart(filter->state(), P);
  }
}

/// One prediction of the motion states with no force, shared by the two
/// hypotheses. Without a force, H1 is re-seeded from H0 every sample: the
/// same motion states, f = 0 and its point r, predicted with the same u
/// over the same Δt. At f = 0 the point enters χ̇ and ∂χ̇/∂χ only through
/// r × f = 0, so H1's motion prediction, its ∂χ̇/∂χ and the left 12 columns
/// of its Φ are H0's, bit for bit (up to the sign of an exact zero). H0
/// computes them once with r = `next_point` (H1's, set when it is
/// re-seeded) and keeps them here with their inputs; H1 takes them when its
/// inputs are those, bit for bit, and computes only Φ's columns of f and r.
/// A memo of a pure function of its key: a stale entry is never used.
struct ZeroForcePrediction {
  /// The point H0's next prediction evaluates ∂χ̇/∂f at (H1's, re-seeded).
  Vector3d next_point = Vector3d::Zero();
  /// The key: the motion states, input, step, RK4 substeps and point of the
  /// last prediction stored (valid once one is).
  bool valid = false;
  Vector12d chi;
  Vector6d u;
  double dt = 0;
  int substeps = 0;
  Vector3d point;
  /// What H0 computed: χ⁻ by RK4, M = ∂χ̇/∂x Δt at (χ, u, f = 0, point)
  /// (12 × 18), the series S = I + M₁₁/2 + M₁₁²/6 and S M₁₁ (Φ − I of H0).
  Vector12d chi_end;
  Matrix12x18d M;
  Matrix12d series;
  Matrix12d series_M11;

  /// Whether the stored prediction is the one of these inputs, bit for bit.
  bool Matches(const Vector18d& x, const Vector6d& u_in, double dt_in, int substeps_in) const;
};

/// H1's model: the platform's 18-state model, taking H0's no-force
/// prediction from the shared store when its inputs are this prediction's
/// (and no known force acts), computing its own otherwise.
class ForceFilterModel : public PlatformFilterModel {
 public:
  explicit ForceFilterModel(const PlatformFilterModel& model) : PlatformFilterModel(model) {}

  /// PlatformFilterModel::Predict's x⁻ and Φ, bit for bit.
  Vector18d Predict(const Vector18d& x, const Vector6d& u, double dt, Matrix18d* Phi) const;
  /// Takes the no-force predictions of `shared` (null: none).
  void set_shared_prediction(std::shared_ptr<const ZeroForcePrediction> shared) {
    shared_ = std::move(shared);
  }

 private:
  std::shared_ptr<const ZeroForcePrediction> shared_;
};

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

using MotionEkf = HypothesisFilter<MotionFilterModel>;
using ForceEkf = HypothesisFilter<ForceFilterModel>;
using PlatformHypothesisEkf = HypothesisFilter<PlatformFilterModel>;

/// H0 on its own, from y0 as MakePlatformEkf starts the EKF (home, at rest,
/// the motion block of P₀, Q and R). Throws InvalidParameter.
MotionEkf MakeMotionEkf(const PlatformModel& model, const EstimatorOptions& estimator,
                        const SensorOptions& sensors);

}  // namespace stewart
