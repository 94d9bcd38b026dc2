// The checks that stop a closed-loop run (sim/closed_loop.h), one call per
// stage of a sample in the order the loop makes them:
//   CheckInterruption  the cancel flag                        "interrupted"
//   CheckTruth         the true pose: a degenerate leg        "pose"
//                      a leg out of its stroke                "stroke"
//                      the validity monitors of the truth     "angle-chart",
//                      (sim/validity_monitor.h)               "below-base", "singular"
//   CheckFilter        a failed prediction or update          "filter"
//   CheckEstimate      the estimate's angle chart             "angle-chart"
//                      a runaway estimate (divergence)        "filter"
//                      a sustained NIS (when enabled)         "filter"
//   CheckControl       non-finite leg forces                  "controller"
// Each returns an ok Status when nothing trips. Two stops come with their
// status from elsewhere: the plant's integration to the next sample
// (CvodePlant::Advance, "plant" with the time CVODE reached) and a
// controller that throws, B(q̂) singular ("pose", ClosedLoop::Control).
#pragma once

#include <atomic>
#include <limits>

#include "stewart/common/status.h"
#include "stewart/model/platform_model.h"
#include "stewart/sim/external_load.h"
#include "stewart/sim/sample.h"
#include "stewart/sim/scenario.h"

namespace stewart {

/// N, the bound on |f̂| beyond which the filter counts as diverged:
/// config.monitor.divergence_force, or when that is NaN 10 × (m_design g +
/// the largest |f(t_k)| of `load` over the n_samples sample times): a
/// runaway estimate, far beyond any push of the spec plus a design error of
/// the whole weight.
double DivergenceForceBound(const ScenarioConfig& config, const ExternalLoad& load, long n_samples);

class SampleMonitor {
 public:
  /// `model`: the true platform (copied); `config`: its monitor, actuator
  /// (stroke range) and sample period (the windows in samples);
  /// `cancel` (may be null) is read by CheckInterruption and must outlive
  /// the monitor; `force_bound` (N): DivergenceForceBound (+infinity: none).
  SampleMonitor(const PlatformModel& model, const ScenarioConfig& config,
                const std::atomic<bool>* cancel = nullptr,
                double force_bound = std::numeric_limits<double>::infinity());

  /// "interrupted" at t once the cancel flag is set.
  Status CheckInterruption(double t) const;

  /// The truth s.chi at s.t: "pose" when the shortest leg is not longer than
  /// monitor.min_leg_length, "stroke" when a leg is outside [stroke_min,
  /// stroke_max], then CheckTrueValidity of the pose.
  Status CheckTruth(const Sample& s) const;

  /// A filter's own status (Estimator::Predict, Estimator::Update, which
  /// know no time), stamped with the sample time t.
  static Status CheckFilter(Status filter, double t);

  /// The estimate after the update: CheckEstimateValidity of s.x_hat; then
  /// divergence, "filter" once s.leg_innovation has been above
  /// monitor.divergence_innovation, or |f̂| above the force bound, for
  /// max(1, round(divergence_window / Δt)) consecutive samples; then the
  /// NIS, "filter" once s.nis has been above monitor.nis_limit for
  /// max(1, round(nis_window / Δt)) consecutive samples. Counts, so call it
  /// once per sample, in order.
  Status CheckEstimate(const Sample& s);

  /// "controller" when s.u is not finite.
  static Status CheckControl(const Sample& s);

  /// Consecutive samples so far with the NIS above its limit.
  long nis_run() const { return nis_run_; }
  /// Consecutive samples so far with the estimate beyond a divergence bound.
  long divergence_run() const { return divergence_run_; }

 private:
  PlatformModel model_;
  FailureMonitor monitor_;
  double stroke_min_, stroke_max_;
  double force_bound_;
  long nis_window_samples_, divergence_window_samples_;
  const std::atomic<bool>* cancel_;
  long nis_run_ = 0;
  long divergence_run_ = 0;
};

}  // namespace stewart
