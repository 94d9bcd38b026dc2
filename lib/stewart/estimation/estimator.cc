#include "stewart/estimation/estimator.h"

#include <cmath>

#include "stewart/estimation/mh_ekf.h"

namespace stewart {
namespace {

// Whether the symmetric P is positive definite: the Cholesky factorisation
// P = LLᵀ (lower triangle only) completes with every pivot > 0, the test of
// Eigen::LLT's info() == Success. Written out on the fixed 18×18 size
// because Eigen's LLT also computes the L1 norm and works on dynamic-size
// blocks: 9.5 k instructions per call against ~6.8 k here (callgrind), and
// only the verdict is used.
bool IsPositiveDefinite(const Matrix18d& P) {
  constexpr int n = 18;
  Matrix18d L = P;
  for (int k = 0; k < n; ++k) {
    double pivot = L(k, k);
    for (int j = 0; j < k; ++j) pivot -= L(k, j) * L(k, j);
    if (pivot <= 0.0) return false;
    const double l_kk = std::sqrt(pivot);
    L(k, k) = l_kk;
    for (int i = k + 1; i < n; ++i) {
      double s = L(i, k);
      for (int j = 0; j < k; ++j) s -= L(i, j) * L(k, j);
      L(i, k) = s / l_kk;
    }
  }
  return true;
}

}  // namespace

bool BoundUnmeasuredPoint(const std::array<bool, 3>& point_axes, double std_bound, Matrix18d* P) {
  bool changed = false;
  const double bound = std_bound * std_bound;
  for (int a = 0; a < 3; ++a) {
    const int i = state::kPoint + a;
    if (point_axes[a] || !((*P)(i, i) > bound)) continue;
    const double s = std_bound / std::sqrt((*P)(i, i));
    P->row(i) *= s;
    P->col(i) *= s;
    (*P)(i, i) = bound;
    changed = true;
  }
  return changed;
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
  Matrix18d P = ekf_.covariance();
  if (BoundUnmeasuredPoint(point_axes_, point_bound_, &P)) ekf_.set_covariance(P);
  return {};
}

EstimatorUpdate EkfEstimator::UpdateFilter(PlatformEkf* ekf, const Vector9d& y,
                                           PlatformEkf::UpdateResult* result) {
  EstimatorUpdate out;
  const auto update = ekf->Update(FilterInput(y, ekf->model().point_axes()));
  if (result != nullptr) *result = update;
  if (!update.status.ok()) {
    out.status = update.status;
    return out;
  }
  out.nis = update.nis;
  if (!IsPositiveDefinite(ekf->covariance())) {
    out.status = {StopReason::kFilter, 0, "the filter covariance lost positive definiteness"};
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
