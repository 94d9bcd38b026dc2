#include "stewart/estimation/estimator.h"

#include <cmath>

#include "stewart/common/small_cholesky.h"
#include "stewart/estimation/mh_ekf.h"

namespace stewart {
namespace {

// Whether point axis a is unmeasured and its variance above `bound` (a NaN
// variance is not).
bool AboveBound(const std::array<bool, 3>& point_axes, double bound, const Matrix18d& P, int a) {
  const int i = state::kPoint + a;
  return !point_axes[a] && P(i, i) > bound;
}

}  // namespace

bool BoundUnmeasuredPoint(const std::array<bool, 3>& point_axes, double std_bound, Matrix18d* P) {
  bool changed = false;
  const double bound = std_bound * std_bound;
  for (int a = 0; a < 3; ++a) {
    if (!AboveBound(point_axes, bound, *P, a)) continue;
    const int i = state::kPoint + a;
    const double s = std_bound / std::sqrt((*P)(i, i));
    P->row(i) *= s;
    P->col(i) *= s;
    (*P)(i, i) = bound;
    changed = true;
  }
  return changed;
}

bool ExceedsPointBound(const std::array<bool, 3>& point_axes, double std_bound,
                       const Matrix18d& P) {
  const double bound = std_bound * std_bound;
  return AboveBound(point_axes, bound, P, 0) || AboveBound(point_axes, bound, P, 1) ||
         AboveBound(point_axes, bound, P, 2);
}

EkfEstimator::EkfEstimator(const PlatformModel& model, const EstimatorOptions& estimator,
                           const SensorOptions& sensors, const Vector9d& y0,
                           const Vector12d* initial_motion)
    : ekf_(MakePlatformEkf(model, estimator, sensors, y0)),
      point_axes_(sensors.point_axes),
      point_bound_(estimator.unmeasured_point_std) {
  if (initial_motion != nullptr) {
    Vector18d x = ekf_.state();
    x.head<state::kPlantSize>() = *initial_motion;
    ekf_.set_state(x);
  }
}

Status EkfEstimator::PredictionFailure() {
  return {StopReason::kFilter, 0, "the filter prediction became non-finite"};
}

Status EkfEstimator::Predict(const Vector6d& u, double dt) {
  if (!ekf_.Predict(u, dt)) return PredictionFailure();
  BoundUnmeasuredPoint(point_axes_, point_bound_, &ekf_);
  return {};
}

EstimatorUpdate EkfEstimator::UpdateOutcome(const Status& status, double nis,
                                            const Vector9d& innovation, int measured_point_axes,
                                            const Matrix18d& P) {
  EstimatorUpdate out;
  if (!status.ok()) {
    out.status = status;
    return out;
  }
  out.nis = nis;
  out.nis_dof = kLegs + measured_point_axes;
  out.leg_innovation = innovation.head<kLegs>().cwiseAbs().maxCoeff();
  Matrix18d L = P;
  if (!FactorCholeskyInPlace(&L)) {  // common/small_cholesky.h
    out.status = {StopReason::kFilter, 0, "the filter covariance lost positive definiteness"};
  } else {
    out.motion_factor = L.topLeftCorner<state::kPlantSize, state::kPlantSize>();
  }
  return out;
}

EstimatorUpdate EkfEstimator::Update(const Vector9d& y) {
  const auto update = ekf_.Update(FilterInput(y, ekf_.model().point_axes()));
  return UpdateOutcome(update.status, update.nis, update.innovation,
                       ekf_.model().measured_point_axes(), ekf_.covariance());
}

std::unique_ptr<Estimator> MakeEstimator(const PlatformModel& model,
                                         const EstimatorOptions& estimator,
                                         const SensorOptions& sensors, const Vector9d& y0,
                                         double sample_period, const Vector12d* initial_motion) {
  switch (estimator.kind) {
    case EstimatorOptions::Kind::kMhEkf:
      return std::make_unique<MhEkfEstimator>(model, estimator, sensors, y0, sample_period,
                                              initial_motion);
    case EstimatorOptions::Kind::kEkf:
      break;
  }
  return std::make_unique<EkfEstimator>(model, estimator, sensors, y0, initial_motion);
}

}  // namespace stewart
