#include "stewart/estimation/estimator.h"

#include <cmath>

#include "stewart/estimation/mh_ekf.h"
#include "stewart/estimation/quantisation_floor.h"
#include "stewart/common/small_cholesky.h"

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

void BoundUnmeasuredPoint(const std::array<bool, 3>& point_axes, double std_bound,
                          PlatformEkf* ekf) {
  const Matrix18d& P = ekf->covariance();
  const double bound = std_bound * std_bound;
  if (!AboveBound(point_axes, bound, P, 0) && !AboveBound(point_axes, bound, P, 1) &&
      !AboveBound(point_axes, bound, P, 2)) {
    return;  // nothing to bound: no copy of P
  }
  Matrix18d P_bounded = P;
  BoundUnmeasuredPoint(point_axes, std_bound, &P_bounded);
  ekf->set_covariance(P_bounded);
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

EstimatorUpdate EkfEstimator::UpdateFilter(PlatformEkf* ekf, const Vector9d& y,
                                           PlatformEkf::UpdateResult* result, double leg_floor) {
  EstimatorUpdate out;
  const auto update = ekf->Update(FilterInput(y, ekf->model().point_axes()));
  if (result != nullptr) *result = update;
  if (!update.status.ok()) {
    out.status = update.status;
    return out;
  }
  FloorFilterLegVariance(ekf->model().platform(), leg_floor, ekf);
  out.nis = update.nis;
  out.nis_dof = kLegs + ekf->model().measured_point_axes();
  out.leg_innovation = update.innovation.head<kLegs>().cwiseAbs().maxCoeff();
  Matrix18d L = ekf->covariance();
  if (!FactorCholeskyInPlace(&L)) {  // common/small_cholesky.h
    out.status = {StopReason::kFilter, 0, "the filter covariance lost positive definiteness"};
  } else {
    out.motion_factor = L.topLeftCorner<state::kPlantSize, state::kPlantSize>();
  }
  return out;
}

EstimatorUpdate EkfEstimator::Update(const Vector9d& y) { return UpdateFilter(&ekf_, y); }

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
