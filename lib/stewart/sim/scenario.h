// A closed-loop experiment, fully specified: platform, plant, controller,
// estimator, sensors, external force and timing (doc/model.md "Scenarios" and
// "Sampling, plant and noise"). Plain structs with defaults and Validate().
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stewart/control/controller.h"
#include "stewart/estimation/platform_filter.h"
#include "stewart/model/platform_model.h"
#include "stewart/sim/cvode_plant.h"
#include "stewart/sim/external_load.h"
#include "stewart/sim/force_events.h"
#include "stewart/sim/reference.h"

namespace stewart {

/// The point of application r(t) of the external force.
struct ForcePointPath {
  enum class Kind { kFixed, kCircle };
  Kind kind = Kind::kFixed;
  Vector3d position{0.1, 0.0, 0.0};  // m, W axes from the platform origin (kFixed)
  double radius = 0.4;               // m (kCircle): r(t) = radius (cos φ, sin φ, 0)
  double period = 2.0;               // s per turn, counter-clockwise seen from +z (kCircle)
  double phase = 0.0;                // rad, φ(0) (kCircle); φ(t) = phase + 2π t / period

  /// r(t) (m, W axes); continuous in t.
  Vector3d At(double t) const;
};

/// The external force: a constant vector switched on and off by sample index
/// (it acts over [t_k, t_k+1) when on ≤ t_k < off), applied at a point path.
struct ForceProfile {
  Vector3d vector{1.0, -0.5, 7.0};  // N, in W (the paper's force)
  double on = 2.0;                  // s
  double off = 4.0;                 // s; +infinity for "until the end"
  ForcePointPath point;
  /// Beyond the paper (force_events.h): rise and fall time of each event;
  /// an oscillation added while on; a list of events replacing the single
  /// step (vector, on, off); a force history from a CSV file replacing both.
  double ramp = 0.0;  // s; 0: a step
  ForceOscillation oscillation;
  std::vector<ForceEvent> events;
  std::string profile_file;                   // the CSV as given in the spec; "": none
  std::shared_ptr<const ForceTable> profile;  // its contents (read by the spec loader)

  /// First sample index k with t_k = k·dt ≥ on (and likewise for off).
  long OnSample(double dt) const;
  long OffSample(double dt) const;
  /// The load the plant integrates: the force is on over
  /// [OnSample·dt, OffSample·dt), jumps listed as discontinuities.
  ExternalLoad MakeLoad(double dt) const;
};

/// Optional actuator limits (off by default): a leg force limit, applied by
/// saturation and counted, and a stroke range of the leg lengths, whose
/// violation stops the run.
struct ActuatorLimits {
  double force_limit = std::numeric_limits<double>::infinity();  // N, |u_i| ≤ limit
  double stroke_min = 0.0;                                       // m, shortest leg length
  double stroke_max = std::numeric_limits<double>::infinity();   // m, longest leg length
  /// First-order lag τ u̇ = u_cmd − u of every leg force (s; 0: ideal, the
  /// command acts at once). See sim/actuator_lag.h.
  double time_constant = 0.0;
};

/// When a run counts as numerically failed (besides integrator failures and
/// non-finite values); doc/model.md "Divergence and consistency". A filter
/// has diverged when its estimate has left what the sensors and the physics
/// allow, for divergence_window seconds: its prediction misses a measured leg
/// by more than divergence_innovation, or |f̂| exceeds divergence_force. An
/// inconsistent filter (its NIS too large for its covariance) is not stopped
/// by default: the metrics mean_nis and nis_above_999 report it.
struct FailureMonitor {
  /// NIS above which, for nis_window seconds, the run stops as "filter";
  /// +infinity (the default, or null in a spec): off.
  double nis_limit = std::numeric_limits<double>::infinity();
  double nis_window = 2.0;  // s the NIS must stay above nis_limit
  /// m: a prediction that misses a measured leg length by more than this
  /// (2000 × the default σ_l, 200 quanta of a 0.1 mm encoder; the paper's
  /// EKF misses by up to 6 mm for tens of milliseconds at an onset) has lost
  /// the pose the legs pin down; +infinity: off.
  double divergence_innovation = 0.02;
  /// N: a force estimate larger than this has run away; NaN (the default,
  /// null in a spec): 10 × (m_design g + the largest |f| of the force
  /// profile), see DivergenceForceBound; +infinity: off.
  double divergence_force = std::numeric_limits<double>::quiet_NaN();
  double divergence_window = 0.5;  // s either quantity must stay beyond its bound
  double min_leg_length = 1e-6;    // m: a shorter true leg is a degenerate pose
  // Physical validity (sim/validity_monitor.h; doc/model.md "Physical validity").
  double angle_chart_margin = 0.2;  // rad from θy = ±π/2 (cond E(θ) ≈ 10 there); 0: off
  double min_joint_height = 0.0;    // m, least z of a platform joint; -infinity: off
  double min_conditioning = 0.01;   // least σ_min/σ_max of the true B(q); 0: off
};

/// The initial true state and where the filter starts (doc/model.md "Force
/// profiles, initial state, reference trajectories").
struct InitialState {
  /// Pose [t; θ] (m, rad); NaN (the default): the platform's home.
  Vector6d pose = Vector6d::Constant(std::numeric_limits<double>::quiet_NaN());
  Vector6d twist = Vector6d::Zero();  // [ṫ; ω] (m/s, rad/s)
  /// false: the filter starts from its own prior (home at rest); true: from
  /// the true initial pose and twist.
  bool filter_from_truth = false;
};

/// Everything one closed-loop run needs.
struct ScenarioConfig {
  PlatformParameters platform;  // the plant (and the sensors' geometry)
  /// The model the controller (u₀, A, D, K) and the filter are built on;
  /// empty: the platform itself (see DesignPlatform).
  std::optional<PlatformParameters> design;
  PlantOptions plant;
  ControllerOptions controller;
  EstimatorOptions estimator;
  SensorOptions sensors;
  ForceProfile force;
  double duration = 8.0;        // s
  double sample_period = 1e-3;  // s
  std::uint64_t seed = 1;       // measurement-noise generator
  double steady_from = 4.0;     // s, start of the window of steady_angle_error
  ActuatorLimits actuator;
  FailureMonitor monitor;
  InitialState initial;
  ReferenceOptions reference;

  /// Throws InvalidParameter naming the field of the first invalid value
  /// (non-positive duration or sample period, on ≥ off, non-finite force, a
  /// circle with non-positive radius or period, and each sub-struct's own).
  void Validate() const;

  /// The design model: `design` if set, else `platform`.
  const PlatformParameters& DesignPlatform() const { return design ? *design : platform; }
};

/// Validates `design` as PlatformParameters and builds its model (legs at the
/// home pose), rethrowing InvalidParameter with the field renamed
/// "platform.X" → "design.X".
void ValidateDesignPlatform(const PlatformParameters& design);

/// The paper's experiments (doc/model.md "Scenarios"): "step-without-feedforward"
/// (Fig. 6), "step-with-feedforward" (Figs. 7–9), "circle" (Figs. 10–12) and
/// "circle-noisy" (Figs. 13–15). Throws std::invalid_argument for another name.
ScenarioConfig PaperScenario(const std::string& name);

/// The names PaperScenario accepts, in the paper's order.
std::vector<std::string> PaperScenarioNames();

}  // namespace stewart
