#include "stewart/estimation/mh_ekf_filters.h"

#include <cmath>
#include <stdexcept>

#include "stewart/estimation/jacobian_products.h"
#include "stewart/model/augmented_model.h"
#include "stewart/model/dynamics.h"
#include "stewart/model/kinematics.h"

namespace stewart {

bool ZeroForcePrediction::Matches(const Vector18d& x, const Vector6d& u_in, double dt_in,
                                  int substeps_in) const {
  // == on doubles: a NaN never matches, and ±0 match (they predict the same).
  return valid && (x.segment<3>(state::kForce).array() == 0.0).all() &&
         x.head<state::kPlantSize>() == chi && x.segment<3>(state::kPoint) == point && u_in == u &&
         dt_in == dt && substeps_in == substeps;
}

Vector18d ForceFilterModel::Predict(const Vector18d& x, const Vector6d& u, double dt,
                                    Matrix18d* Phi) const {
  const bool known = (known_force().array() != 0.0).any();
  if (Phi == nullptr || shared_ == nullptr || known ||
      !shared_->Matches(x, u, dt, prediction_substeps())) {
    return PlatformFilterModel::Predict(x, u, dt, Phi);
  }
  // H0's prediction of these inputs (ZeroForcePrediction): χ⁻, and Φ's left
  // 12 columns; f and r stay (each RK4 step adds (h/6)·0 to them).
  Vector18d x_end;
  x_end.head<state::kPlantSize>() = shared_->chi_end;
  x_end.tail<6>() = (x.tail<6>().array() + 0.0).matrix();
  Phi->setIdentity();
  Phi->topLeftCorner<state::kPlantSize, state::kPlantSize>() += shared_->series_M11;
  for (int j = state::kPlantSize; j < state::kFilterSize; ++j) {
    Phi->col(j).head<state::kPlantSize>() +=
        internal::TimesMotionJacobianColumn(shared_->series, shared_->M, j);
  }
  return x_end;
}

MotionFilterModel::MotionFilterModel(const PlatformModel& model, int prediction_substeps)
    : model_(model), substeps_(prediction_substeps) {
  CheckPredictionSubsteps(prediction_substeps);
}

Vector12d MotionFilterModel::Predict(const Vector12d& x, const Vector6d& u, double dt,
                                     Matrix12d* Phi) const {
  if (!std::isfinite(dt) || !(dt > 0)) {
    throw std::invalid_argument("MotionFilterModel::Predict: dt must be finite and > 0");
  }
  // χ̇ with f = r = 0: the evaluation the EKF's CalcAugmentedStateDerivative
  // makes of its motion block, without the 18-state vectors around it.
  auto derivative = [&](const Vector12d& chi) {
    return CalcStateDerivative(model_, chi, u, Vector3d::Zero(), Vector3d::Zero());
  };
  Matrix12x18d M;
  Matrix12d series, series_M11;
  if (Phi != nullptr) {
    // ∂χ̇/∂x at f = 0 and r = H1's point when shared (its columns of χ do not
    // depend on r at f = 0: ZeroForcePrediction), else r = 0.
    const Vector3d r = shared_ != nullptr ? shared_->next_point : Vector3d::Zero();
    M = CalcClosedFormJ_chidot_x(model_, x, u, Vector3d::Zero(), r) * dt;
    // The series of PlatformFilterModel::Predict with M = M₁₁ (jacobian_products.h).
    const Matrix12d M11 = M.leftCols<state::kPlantSize>();
    series = internal::MotionSeries(M11);
    series_M11 = internal::TimesMotionJacobian(series, M11);
    Phi->setIdentity();
    *Phi += series_M11;
  }
  const double h = dt / substeps_;
  Vector12d x_end = x;
  for (int n = 0; n < substeps_; ++n) {
    const Vector12d k1 = derivative(x_end);
    const Vector12d k2 = derivative(x_end + 0.5 * h * k1);
    const Vector12d k3 = derivative(x_end + 0.5 * h * k2);
    const Vector12d k4 = derivative(x_end + h * k3);
    x_end += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  if (Phi != nullptr && shared_ != nullptr) {
    ZeroForcePrediction& share = *shared_;
    share.chi = x;
    share.u = u;
    share.dt = dt;
    share.substeps = substeps_;
    share.point = share.next_point;
    share.chi_end = x_end;
    share.M = M;
    share.series = series;
    share.series_M11 = series_M11;
    share.valid = true;
  }
  return x_end;
}

Vector6d MotionFilterModel::Measure(const Vector12d& x, Matrix6x12d* H) const {
  if (H == nullptr) return CalcLegLengths(model_, x.head<6>());
  Matrix6d J_l;
  const Vector6d l = CalcLegLengthsAndJacobian(model_, x.head<6>(), &J_l);
  H->setZero();
  H->leftCols<6>() = J_l;
  return l;
}

MotionEkf MakeMotionEkf(const PlatformModel& model, const EstimatorOptions& estimator,
                        const SensorOptions& sensors) {
  estimator.Validate();
  sensors.Validate();
  Vector12d x0 = Vector12d::Zero();
  x0.head<6>() = model.home();
  return MotionEkf(
      MotionFilterModel(model, estimator.prediction_substeps), x0,
      CalcInitialCovariance(estimator, sensors)
          .topLeftCorner<state::kPlantSize, state::kPlantSize>(),
      CalcProcessNoiseCovariance(estimator).topLeftCorner<state::kPlantSize, state::kPlantSize>(),
      CalcMeasurementNoiseCovariance(sensors).topLeftCorner<kLegs, kLegs>());
}

}  // namespace stewart
