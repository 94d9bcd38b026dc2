// The checks that stop a closed-loop run (sim/closed_loop.h), one call per
// stage of a sample in the order the loop makes them:
//   CheckInterruption  the cancel flag                        "interrupted"
//   CheckTruth         the true pose: a degenerate leg        "pose"
//                      a leg out of its stroke                "stroke"
//                      the validity monitors of the truth     "angle-chart",
//                      (sim/validity_monitor.h)               "below-base", "singular"
//   CheckFilter        a failed prediction or update          "filter"
//   CheckEstimate      the estimate's angle chart             "angle-chart"
//                      a sustained NIS (divergence)           "filter"
//   CheckControl       non-finite leg forces                  "controller"
// Each returns an ok Status when nothing trips. Two stops come with their
// status from elsewhere: the plant's integration to the next sample
// (CvodePlant::Advance, "plant" with the time CVODE reached) and a
// controller that throws, B(q̂) singular ("pose", ClosedLoop::Control).
#pragma once

#include <atomic>

#include "stewart/model/platform_model.h"
#include "stewart/model/status.h"
#include "stewart/sim/sample.h"
#include "stewart/sim/scenario.h"

namespace stewart {

class SampleMonitor {
 public:
  /// `model`: the true platform (copied); `config`: its monitor, actuator
  /// (stroke range) and sample period (the NIS window in samples). `cancel`
  /// (may be null) is read by CheckInterruption and must outlive the monitor.
  SampleMonitor(const PlatformModel& model, const ScenarioConfig& config,
                const std::atomic<bool>* cancel = nullptr);

  /// "interrupted" at t once the cancel flag is set.
  Status CheckInterruption(double t) const;

  /// The truth s.chi at s.t: "pose" when the shortest leg is not longer than
  /// monitor.min_leg_length, "stroke" when a leg is outside [stroke_min,
  /// stroke_max], then CheckTrueValidity of the pose.
  Status CheckTruth(const Sample& s) const;

  /// A filter's own status (Estimator::Predict, Estimator::Update, which
  /// know no time), stamped with the sample time t.
  static Status CheckFilter(Status filter, double t);

  /// The estimate after the update: CheckEstimateValidity of s.x_hat, then
  /// the NIS: "filter" once s.nis has been above monitor.nis_limit for
  /// max(1, round(nis_window / Δt)) consecutive samples. Counts, so call it
  /// once per sample, in order.
  Status CheckEstimate(const Sample& s);

  /// "controller" when s.u is not finite.
  static Status CheckControl(const Sample& s);

  /// Consecutive samples so far with the NIS above its limit.
  long nis_run() const { return nis_run_; }

 private:
  PlatformModel model_;
  FailureMonitor monitor_;
  double stroke_min_, stroke_max_;
  long nis_window_samples_;
  const std::atomic<bool>* cancel_;
  long nis_run_ = 0;
};

}  // namespace stewart
