// The closed loop of doc/model.md, one sample at a time: measure y_k at t_k;
// predict the filter from t_{k−1} (skipped at k = 0); update with y_k; compute
// u_k = u₀ + K(x̂₁₂ − χ_ref) + u_ff; hold u_k while CVODE advances the plant
// to t_{k+1}. ClosedLoop makes one sample per Step(), checked by its
// SampleMonitor (sim/sample_monitor.h); RunClosedLoop steps it to the end,
// streaming the samples to a sink, so memory does not grow with the duration.
#pragma once

#include <atomic>
#include <functional>
#include <memory>

#include "stewart/common/status.h"
#include "stewart/control/controller.h"
#include "stewart/estimation/estimator.h"
#include "stewart/model/platform_model.h"
#include "stewart/sim/actuator_lag.h"
#include "stewart/sim/cvode_plant.h"
#include "stewart/sim/external_load.h"
#include "stewart/sim/reference.h"
#include "stewart/sim/sample.h"
#include "stewart/sim/sample_monitor.h"
#include "stewart/sim/scenario.h"
#include "stewart/sim/sensors.h"

namespace stewart {

/// Number of samples of a run of `config`: N + 1 for t_0 … t_N,
/// N = ⌊duration / sample_period⌋ (t_N ≤ duration; a ratio within 1e-9 of
/// an integer counts as that integer).
long CountSamples(const ScenarioConfig& config);

/// One run of a scenario, a sample at a time. Sample k (t_k = k·Δt) is made
/// by the four parts of Step(), in this order:
///   AdvancePlant  k > 0: the plant from t_{k−1} to t_k under u_{k−1} (held,
///                 through the actuator lag), the load f(t), r(t);
///   Sense         the interruption check, the truth χ(t_k) and r(t_k) and
///                 their monitors, y_k (measured at construction for k = 0);
///   Estimate      k > 0: the prediction with u_{k−1}; the update with y_k;
///                 the monitors of the estimate;
///   Control       u_k (reference, controller, feedforward), its monitor,
///                 the saturation, the integrator ξ_{k+1}, f(t_k).
/// The first part whose status is not ok stops the run: done(), and status()
/// says why. Not copyable (it owns the plant's integrator and the filter).
class ClosedLoop {
 public:
  /// Validates `config` (throws InvalidParameter), builds the plant at its
  /// initial state (default: home at rest), the sensors, the controller and
  /// the filter on the design model, and measures y_0. `cancel` (may be
  /// null; must outlive the loop): once true, the next sample stops the run
  /// as "interrupted".
  explicit ClosedLoop(const ScenarioConfig& config, const std::atomic<bool>* cancel = nullptr);
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  /// Makes sample k = samples(): ok, with the sample in sample(); or the
  /// status that stopped the run. Throws std::logic_error when done().
  const Status& Step();

  /// The parts of Step(), for timing them apart (bench/closed_loop_bench.cc):
  /// calling the four in order is Step(). Each returns the run's status and
  /// does nothing once it is not ok; one out of order throws
  /// std::logic_error.
  const Status& AdvancePlant();
  const Status& Sense();
  const Status& Estimate();
  const Status& Control();

  /// All CountSamples() samples made, or the run stopped.
  bool done() const { return !status_.ok() || samples_ == n_samples_; }
  /// ok, the last sample's time once done; or what stopped the run.
  const Status& status() const { return status_; }
  /// The sample last made (partly updated after a failure).
  const Sample& sample() const { return s_; }
  /// Samples made so far (each complete and ok).
  long samples() const { return samples_; }
  long saturated_samples() const { return saturated_samples_; }
  /// The plant's integrator statistics so far.
  IntegratorCounters counters() const { return plant_.counters(); }
  const Estimator& estimator() const { return *estimator_; }
  const LinearController& controller() const { return controller_; }
  const ScenarioConfig& config() const { return config_; }

  /// A control law in place of the built-in controller: u_k = law(t_k, x̂_k,
  /// χ_ref), χ_ref the 12-vector the built-in controller would track at t_k
  /// ([q_ref; q̇_ref]). Called once per sample by Control(); its u is the
  /// whole command (u_ff is recorded as zero), checked, saturated and
  /// recorded as the built-in one is. An exception from `law` propagates out
  /// of Control() (Step()) with the sample incomplete: the loop must not be
  /// stepped again. Empty: the built-in controller.
  using ControlLaw =
      std::function<Vector6d(double t, const Vector18d& x_hat, const Vector12d& chi_ref)>;
  void set_control_law(ControlLaw law) { law_ = std::move(law); }

 private:
  enum class Part { kAdvancePlant, kSense, kEstimate, kControl };
  void Enter(Part part);
  const Status& Stop(Status status);

  const ScenarioConfig config_;
  const PlatformModel model_;   // the plant (and the sensors' geometry)
  const PlatformModel design_;  // what the controller and the filter know
  const double dt_;
  const long n_samples_;
  const ExternalLoad load_;
  CvodePlant plant_;
  SensorSimulator sensors_;
  LinearController controller_;  // holds the integrator state ξ
  ActuatorLag actuator_;
  const ReferenceTrajectory reference_;
  SampleMonitor monitor_;
  std::unique_ptr<Estimator> estimator_;  // built from y_0
  ControlLaw law_;                        // empty: controller_

  Sample s_;
  Status status_;
  Part next_ = Part::kAdvancePlant;
  long samples_ = 0;
  long saturated_samples_ = 0;
};

/// Outcome of RunClosedLoop.
struct ClosedLoopResult {
  Status status;
  long samples = 0;             // samples delivered to the sink
  long saturated_samples = 0;   // samples whose u was clipped by the force limit
  IntegratorCounters counters;  // of the plant's integrator
};

/// Runs `config` through a ClosedLoop to its end, delivering each sample to
/// `sink` (may be null). Throws InvalidParameter for an invalid config;
/// numerical failures and an interruption (`cancel`) are returned in the
/// status.
ClosedLoopResult RunClosedLoop(const ScenarioConfig& config, SampleSink* sink,
                               const std::atomic<bool>* cancel = nullptr);

}  // namespace stewart
