#include "stewart/estimation/latency_compensation.h"

#include <cmath>

#include "stewart/common/small_cholesky.h"

namespace stewart {

Vector6d BelievedActuator::Hold(const Vector6d& u_cmd, double dt) {
  if (tau_ == 0) return u_cmd;
  const double decay = std::exp(-dt / tau_);
  // ∫₀^Δt (u_cmd + (u − u_cmd) e^{−s/τ}) ds / Δt.
  const Vector6d mean = u_cmd + (u_ - u_cmd) * (tau_ / dt * (1 - decay));
  u_ = u_cmd + (u_ - u_cmd) * decay;
  return mean;
}

LatencyCompensation::LatencyCompensation(std::unique_ptr<Estimator> inner,
                                         const PlatformModel& model,
                                         const EstimatorOptions& estimator, int delay,
                                         double time_constant, const Vector6d& u0)
    : inner_(std::move(inner)),
      reprediction_(PlatformFilterModel(model, estimator.prediction_substeps),
                    CalcProcessNoiseCovariance(estimator), kMaxChunkSamples),
      delay_(delay),
      actuator_(time_constant, u0),
      x_(inner_->estimate()),
      P_(inner_->covariance()) {}

Status LatencyCompensation::Predict(const Vector6d& u, double dt) {
  reprediction_.Push(actuator_.Hold(u, dt), dt);
  return {};
}

EstimatorUpdate LatencyCompensation::Update(const Vector9d& y) {
  const long k = updates_++;
  EstimatorUpdate out;
  if (k == 0 || k > delay_) {
    if (k > 0) {  // to t_{k−d} with the input held over [t_{k−d−1}, t_{k−d})
      const auto [u, dt] = reprediction_.PopOldest();
      if (Status predicted = inner_->Predict(u, dt); !predicted.ok()) {
        out.status = std::move(predicted);
        return out;
      }
    }
    out = inner_->Update(y);
    if (!out.status.ok()) return out;
  }
  // k ≤ d: y_k repeats y₀, whose information is in already.
  Repredict();
  if (reprediction_.empty() && out.motion_factor) return out;  // x_, P_ are the wrapped filter's
  Matrix12d L = P_.topLeftCorner<state::kPlantSize, state::kPlantSize>();
  if (FactorCholeskyInPlace(&L)) {
    out.motion_factor = L;
  } else {
    out.motion_factor.reset();
    out.status = {StopReason::kFilter, 0, "the re-predicted covariance lost positive definiteness"};
  }
  return out;
}

void LatencyCompensation::Repredict() {
  x_ = inner_->estimate();
  P_ = inner_->covariance();
  // The bias acts over the span too; the states the wrapped filter holds
  // exactly (zero variance: mh-ekf's f ≡ 0 under its no-force hypothesis)
  // take no process noise (Reprediction::Apply).
  reprediction_.model().set_known_force(inner_->bias_force());
  reprediction_.Apply(&x_, &P_);
}

std::unique_ptr<Estimator> MakeBelievingEstimator(const PlatformModel& model,
                                                  const EstimatorOptions& estimator,
                                                  const SensorOptions& sensors,
                                                  double time_constant, const Vector6d& u0,
                                                  const Vector9d& y0, double sample_period,
                                                  const Vector12d* initial_motion) {
  const SensorOptions believed = BelievedSensors(sensors, estimator.believed);
  const double tau = BelievedTimeConstant(time_constant, estimator.believed);
  auto filter = MakeEstimator(model, estimator, believed, y0, sample_period, initial_motion);
  if (believed.delay == 0 && tau == 0) return filter;
  return std::make_unique<LatencyCompensation>(std::move(filter), model, estimator, believed.delay,
                                               tau, u0);
}

}  // namespace stewart
