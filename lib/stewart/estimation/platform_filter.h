// The extended Kalman filter of the platform (doc/model.md "Extended Kalman
// filter", paper eqs 29–37): the 18-state model x = [t; θ; ṫ; ω; f; r] with
// ḟ = ṙ = 0, measured through y = [l₁ … l₆; r], its tuning, and the factory
// that starts the filter from the first measurement.
#pragma once

#include <array>
#include <limits>

#include "stewart/estimation/kalman_filter.h"
#include "stewart/model/augmented_model.h"
#include "stewart/model/platform_model.h"
#include "stewart/model/sensor_options.h"
#include "stewart/model/types.h"

namespace stewart {

using Matrix9d = Mat<double, 9, 9>;

/// Standard deviations for the six groups of the filter state, in the
/// state's units: position t (m), angle θ (rad), linear velocity ṫ (m/s),
/// angular velocity ω (rad/s), external force f (N), force point r (m).
struct NoiseStd {
  double position;
  double angle;
  double velocity;
  double angular_velocity;
  double force;
  double point;
};

/// Tuning of the filter (doc/model.md "Extended Kalman filter", tuning table).
struct EstimatorOptions {
  /// Per-step process-noise std σ: Q = diag(σ²) is added once per prediction
  /// step (a per-step covariance, not a density, so it depends on Δt).
  NoiseStd process_std{1e-7, 1e-7, 1e-6, 1e-6, 7e-5, 1e-2};
  /// Initial std: P₀ = diag(σ²). A negative `point` means "the point's
  /// measurement std" (the initial r̂ is the first measured point, so its
  /// error is that of one measurement).
  NoiseStd initial_std{1e-4, 1e-4, 1e-3, 1e-3, 1.0, -1.0};
  /// Classical RK4 steps per prediction interval Δt (≥ 1). One suffices at
  /// Δt = 1 ms, far below the dynamics' time constants.
  int prediction_substeps = 1;
  /// Prior std (m) of a force-point coordinate that is not measured
  /// (sensors.point_axes): its prior mean is 0, the platform origin, and its
  /// variance is bounded by this std² (doc/model.md "Unmeasured point axes").
  double unmeasured_point_std = 0.5;

  /// What the filter believes about its sensors and actuators
  /// (estimator.sensors.*, estimator.actuator.*; doc/model.md "The filter's
  /// beliefs about its sensors"). NaN (null in a spec, the default): the
  /// true value of sensors.* / actuator.time_constant, the datasheet.
  struct Beliefs {
    double leg_length_std = std::numeric_limits<double>::quiet_NaN();         // m
    double point_std = std::numeric_limits<double>::quiet_NaN();              // m
    double leg_length_resolution = std::numeric_limits<double>::quiet_NaN();  // m
    double delay = std::numeric_limits<double>::quiet_NaN();                  // whole samples
    double time_constant = std::numeric_limits<double>::quiet_NaN();          // s, actuator lag
  };
  Beliefs believed;

  /// Which estimator runs the loop: the paper's EKF or the two-hypothesis
  /// filter of doc/model.md "Multiple hypotheses" (estimation/mh_ekf.h).
  enum class Kind { kEkf, kMhEkf };
  Kind kind = Kind::kEkf;
  /// Settings of the multiple-hypothesis filter (estimator.mh.*).
  struct MultipleHypothesis {
    double onset_rate = 0.1;  // 1/s: P(no force → force) per sample = rate·Δt
    /// 1/s: P(force → no force) per sample = rate·Δt. Below onset_rate: a
    /// release seed is H1's own Gaussian shifted, with no Occam factor, so
    /// only this prior keeps one noisy sample from dropping the force
    /// (doc/model.md "Multiple hypotheses", false switches).
    double release_rate = 0.001;
    /// N: std of the force prior when H1 is seeded from H0; 3× the largest
    /// force expected (10 N), the Occam factor of the seed's three broad
    /// directions against one-sample false onsets (doc/model.md).
    double onset_force_std = 30.0;
    /// s: how long the force of a seed may already have acted unnoticed by
    /// H0 (the seed correlates f with the motion it would have caused).
    double onset_lag = 0.003;
    /// prune: keep the most probable history per hypothesis (sequence
    /// pruning); imm: textbook IMM moment mixing (the trap of doc/model.md).
    enum class Mixing { kPrune, kImm };
    Mixing mixing = Mixing::kPrune;
  };
  MultipleHypothesis mh;
  /// A slowly varying force at the centre of mass that no push explains:
  /// what a design model that differs from the plant leaves (doc/model.md
  /// "Model error and abrupt changes"). mh-ekf's no-force hypothesis
  /// estimates it as a random walk, its force hypothesis holds it fixed
  /// while a push acts, and the feedforward cancels it. process_std 0 (the
  /// default): no bias, the filters of the paper.
  struct Bias {
    double process_std = 0.0;  // N, per-step std of the bias force's random walk
    double initial_std = 1.0;  // N, its prior std (mean 0)
  };
  Bias bias;

  /// Throws InvalidParameter naming the field ("estimator.process_std.force",
  /// "estimator.initial_std.angle", "estimator.prediction_substeps", …) for a
  /// non-finite or negative process std (zero is allowed), a non-finite or
  /// non-positive initial std (except a negative initial_std.point, the
  /// sentinel above), prediction_substeps < 1, a non-finite or non-positive
  /// unmeasured_point_std or onset_force_std, a negative or non-finite
  /// rate (estimator.mh.onset_rate, …), or a believed value that is neither
  /// NaN nor finite and >= 0 (a believed delay also whole).
  void Validate() const;
};

/// The sensors as the filter believes them: `truth` with each of
/// `believed`'s non-NaN values in its place (the point axes stay the
/// truth's: which axes are measured is known from y).
SensorOptions BelievedSensors(const SensorOptions& truth,
                              const EstimatorOptions::Beliefs& believed);

/// The actuator time constant (s) the filter believes: `believed`'s when
/// not NaN, else the true `time_constant`.
double BelievedTimeConstant(double time_constant, const EstimatorOptions::Beliefs& believed);

/// Throws InvalidParameter("estimator.prediction_substeps") unless
/// prediction_substeps ≥ 1 (the RK4 steps per prediction interval).
void CheckPredictionSubsteps(int prediction_substeps);

/// The 18-state platform model in the form ExtendedKalmanFilter needs.
/// Holds a copy of the PlatformModel, so it is self-contained and copyable.
class PlatformFilterModel {
 public:
  static constexpr int kStates = state::kFilterSize;        // 18
  static constexpr int kMeasurements = measurement::kSize;  // 9
  /// f and r are constant (ḟ = ṙ = 0): Φ's last 6 rows are [0 I], which
  /// ExtendedKalmanFilter uses to nearly halve the work of ΦPΦᵀ.
  static constexpr int kConstantStates = state::kFilterSize - state::kPlantSize;  // 6
  /// h depends on the pose q and the point r only (H = [J_l 0 0 0; 0 0 0 I]):
  /// ExtendedKalmanFilter skips H's zero columns (ṫ, ω, f).
  static constexpr std::array<int, 9> kMeasuredStates = {
      state::kPose,     state::kPose + 1, state::kPose + 2,  state::kPose + 3, state::kPose + 4,
      state::kPose + 5, state::kPoint,    state::kPoint + 1, state::kPoint + 2};
  using Input = Vector6d;  // leg forces u (N), held over the prediction step

  /// Throws InvalidParameter("estimator.prediction_substeps") if
  /// prediction_substeps < 1.
  explicit PlatformFilterModel(const PlatformModel& model, int prediction_substeps = 1,
                               std::array<bool, 3> point_axes = {true, true, true});

  /// x⁻ = x + ∫₀^Δt ẋ dt (18) with ẋ = CalcAugmentedStateDerivative(x, u) and
  /// u held, by `prediction_substeps` classical RK4 steps of Δt/n.
  /// If Phi is not null it receives the state-transition matrix (18×18)
  ///   Φ = I + AΔt + (AΔt)²/2 + (AΔt)³/6 ≈ exp(AΔt),  A = ∂ẋ/∂x at (x, u),
  /// the linearisation at the previous posterior. The truncation error is
  /// ‖AΔt‖⁴/24 ≈ 4e-10 relative for ‖AΔt‖ ~ 1e-2 (Δt = 1 ms), far below the
  /// error of freezing A over the step, O(Δt²‖Ȧ‖). dt in s; throws
  /// std::invalid_argument unless dt is finite and > 0.
  Vector18d Predict(const Vector18d& x, const Vector6d& u, double dt, Matrix18d* Phi) const;

  /// y = h(x) (9, m) = CalcMeasurement; if H is not null it receives
  /// ∂h/∂x (9×18) = CalcMeasurementJacobian. A point axis that is not
  /// measured has h = 0 and a zero row of H: fed y = 0 there (FilterInput),
  /// its innovation is 0, S is block-diagonal in it and its gain column is 0,
  /// so the update is exactly that of the measured rows alone.

  Vector9d Measure(const Vector18d& x, Matrix9x18d* H) const;

  const PlatformModel& platform() const { return model_; }
  int prediction_substeps() const { return substeps_; }
  const std::array<bool, 3>& point_axes() const { return point_axes_; }
  /// How many of the point's axes are measured (0 … 3).
  int measured_point_axes() const {
    return static_cast<int>(point_axes_[0]) + point_axes_[1] + point_axes_[2];
  }
  /// A known force (N, W) at the centre of mass added to the model's
  /// dynamics (ẗ gains f/m), as mh-ekf's force hypothesis holds the bias
  /// force its no-force hypothesis estimated. Zero by default.
  void set_known_force(const Vector3d& force) { known_force_ = force; }
  const Vector3d& known_force() const { return known_force_; }

 private:
  PlatformModel model_;
  int substeps_;
  std::array<bool, 3> point_axes_;
  bool all_axes_;
  Vector3d known_force_ = Vector3d::Zero();
};

using PlatformEkf = ExtendedKalmanFilter<PlatformFilterModel>;

/// Q = diag(σ²) (18×18) from estimator.process_std. Does not validate.
Matrix18d CalcProcessNoiseCovariance(const EstimatorOptions& estimator);

/// P₀ = diag(σ²) (18×18) from estimator.initial_std; the point block uses
/// max(sensors.point_std, kMinFilterSensorStd) when initial_std.point < 0.
/// Does not validate.
Matrix18d CalcInitialCovariance(const EstimatorOptions& estimator, const SensorOptions& sensors);

/// R = diag(σ_l² + q²/12 ×6, σ_r² ×3) (9×9), each σ floored at
/// kMinFilterSensorStd, q = sensors.leg_length_resolution: the variance of
/// the rounding error, uniform over ±q/2, added to the noise's (doc/model.md
/// "The filter's beliefs about its sensors" says where that is only
/// approximate). Does not validate.
Matrix9d CalcMeasurementNoiseCovariance(const SensorOptions& sensors);

/// y as the filter takes it: the unmeasured point axes (NaN in y) set to 0.
Vector9d FilterInput(const Vector9d& y, const std::array<bool, 3>& point_axes);

/// True when every entry of y that `point_axes` says is measured is finite.
bool MeasuredFinite(const Vector9d& y, const std::array<bool, 3>& point_axes);

/// The filter at sample 0, before its first update: x̂₀ = [home pose; 0; 0;
/// f̂ = 0; r̂ = y₀'s force point (0 on an unmeasured axis, with std
/// estimator.unmeasured_point_std)], P₀, Q, R as above. The caller then calls
/// Update(first_measurement). Validates both options (InvalidParameter, see
/// their Validate) and throws InvalidParameter("first_measurement") if y₀'s
/// measured entries are not finite.
PlatformEkf MakePlatformEkf(const PlatformModel& model, const EstimatorOptions& estimator,
                            const SensorOptions& sensors, const Vector9d& first_measurement);

}  // namespace stewart
