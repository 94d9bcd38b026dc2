// Measurements that arrive late and actuators that lag, for any Estimator
// (doc/model.md "The filter's beliefs about its sensors").
//
// Believed delay d: y_k measures the state at t_{k−d}, while the controller
// needs an estimate of t_k. The wrapped filter runs d samples behind: at
// sample k > d it predicts from t_{k−d−1} to t_{k−d} with the input held
// then and fuses y_k; the first d samples, which repeat y₀, add nothing.
// Its estimate is then re-predicted to t_k through the d inputs held since
// (known: the controller computed them), which the filter's own state never
// takes back: the re-prediction is recomputed from the fused estimate every
// sample (Reprediction, estimation/reprediction.h). Cost: d RK4 steps of the
// state and one covariance propagation per kMaxChunkSamples of the d
// (doc/model.md derives it).
//
// Believed actuator lag τ: τ u̇ = u_cmd − u, u(0) = u₀, with the command held
// over each sample. The filter is handed, for each sample, the mean force
// the lagged actuator gives over it, ū = u_cmd + (u_k − u_cmd)(τ/Δt)(1 −
// e^{−Δt/τ}) — the exact impulse of the exponential, its shape within the
// sample a second-order effect — instead of the command.
#pragma once

#include <memory>

#include "stewart/estimation/estimator.h"
#include "stewart/estimation/reprediction.h"

namespace stewart {

/// The believed first-order actuator: the mean force over each held sample.
class BelievedActuator {
 public:
  /// τ (s, ≥ 0; 0: ideal, the command itself) and the force at t = 0 (N).
  BelievedActuator(double time_constant, const Vector6d& u0) : tau_(time_constant), u_(u0) {}
  /// The mean force (N) over [t_k, t_k + dt) under the command u_cmd held
  /// from t_k; advances the actuator's force to t_k + dt.
  Vector6d Hold(const Vector6d& u_cmd, double dt);
  const Vector6d& output() const { return u_; }

 private:
  double tau_;
  Vector6d u_;
};

/// An estimator behind a believed measurement delay and actuator lag.
class LatencyCompensation : public Estimator {
 public:
  /// Samples of the re-prediction propagated with one state-transition
  /// matrix (the series of PlatformFilterModel::Predict over their span Δ,
  /// A frozen at its start): the series' truncation, ‖AΔ‖⁴/24, is ~3e-9 at
  /// Δ = 8 ms and ‖A‖ ≈ 2 1/s (the reference platform at hover), and
  /// freezing A over 8 ms is what the filter's own prediction does over 1 ms
  /// eight times.
  static constexpr int kMaxChunkSamples = 8;

  /// `inner`: the filter of the sensors' time, built from y₀ (MakeEstimator);
  /// `model`: the design model it predicts with; `estimator`: its process
  /// noise and RK4 substeps; `delay` d ≥ 0 samples; `time_constant` τ ≥ 0 s
  /// of the believed lag, starting from `u0` (N).
  LatencyCompensation(std::unique_ptr<Estimator> inner, const PlatformModel& model,
                      const EstimatorOptions& estimator, int delay, double time_constant,
                      const Vector6d& u0);

  /// Stores the believed actuator's mean force under u (N) over dt (s); the
  /// wrapped filter predicts with it when the measurement of its time comes.
  Status Predict(const Vector6d& u, double dt) override;
  /// Fuses y (of d samples ago) in the wrapped filter and re-predicts to now.
  /// Its nis, nis_dof and leg_innovation are the wrapped filter's (NaN for
  /// the first d samples, which carry no new measurement); motion_factor is
  /// that of the re-predicted covariance.
  EstimatorUpdate Update(const Vector9d& y) override;
  /// x̂ and P of the current sample t_k (18, 18×18).
  const Vector18d& estimate() const override { return x_; }
  const Matrix18d& covariance() const override { return P_; }
  EstimatorDiagnostics diagnostics() const override { return inner_->diagnostics(); }
  Vector3d bias_force() const override { return inner_->bias_force(); }
  /// The wrapped filter, d samples behind.
  const Estimator& inner() const { return *inner_; }

 private:
  // x_, P_ ← the wrapped filter's estimate re-predicted through the inputs
  // not yet fused.
  void Repredict();

  std::unique_ptr<Estimator> inner_;
  Reprediction<PlatformFilterModel> reprediction_;  // the mean forces ū not yet fused
  int delay_;
  BelievedActuator actuator_;
  long updates_ = 0;
  Vector18d x_;
  Matrix18d P_;
};

/// The closed loop's estimator on the design `model`: MakeEstimator's on the
/// sensors the filter believes (BelievedSensors of `sensors`), behind a
/// LatencyCompensation when the believed delay or actuator lag
/// (BelievedTimeConstant of `time_constant`, from the hover forces `u0`) is
/// not zero; exactly MakeEstimator's filter otherwise. Throws
/// InvalidParameter for bad options.
std::unique_ptr<Estimator> MakeBelievingEstimator(const PlatformModel& model,
                                                  const EstimatorOptions& estimator,
                                                  const SensorOptions& sensors,
                                                  double time_constant, const Vector6d& u0,
                                                  const Vector9d& y0, double sample_period,
                                                  const Vector12d* initial_motion = nullptr);

}  // namespace stewart
