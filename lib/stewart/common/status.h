// How a computation that can fail numerically ended: the one status type of
// the project. A closed-loop run (sim/closed_loop.h), the plant's
// integration (sim/cvode_plant.h), the estimator's prediction and update
// (estimation/estimator.h), a filter update (estimation/kalman_filter.h) and
// forward kinematics (model/kinematics.h) each report a Status: ok, or the
// reason that stopped it, when, and a one-line message. Failures of this kind
// are expected outcomes, never exceptions.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace stewart {

/// What stopped a run (doc/model.md "Physical validity" for the last three
/// monitors). kNone: nothing, the status is ok.
enum class StopReason {
  kNone,
  kPlant,        // CVODE failure or a non-finite plant state
  kFilter,       // a failed prediction or update, a covariance that lost positive
                 // definiteness, a sustained NIS beyond monitor.nis_limit
  kPose,         // a leg shorter than monitor.min_leg_length, B(q̂) singular,
                 // forward kinematics without a solution
  kStroke,       // a leg outside the actuator's stroke range
  kController,   // non-finite leg forces
  kAngleChart,   // the true or estimated θy within monitor.angle_chart_margin of ±π/2
  kBelowBase,    // a platform joint below monitor.min_joint_height
  kSingular,     // σ_min/σ_max of the true B(q) below monitor.min_conditioning
  kInterrupted,  // a signal (the cancel flag); the last (ParseStopReason)
};

/// The stable text name of `reason`, as stored in a trace's `status_quantity`
/// attribute and printed in messages: "" (kNone), "plant", "filter", "pose",
/// "stroke", "controller", "angle-chart", "below-base", "singular",
/// "interrupted".
std::string_view StopReasonName(StopReason reason);

/// The reason whose StopReasonName is `name` ("" gives kNone); nullopt for
/// any other text.
std::optional<StopReason> ParseStopReason(std::string_view name);

/// The outcome: ok (reason kNone), or stopped by `reason` at `time`.
struct Status {
  StopReason reason = StopReason::kNone;
  /// s: when it stopped; for an ok run or plant step, the time reached. 0
  /// where no time applies (a filter update, forward kinematics) until the
  /// caller sets it.
  double time = 0;
  std::string message;  // why it stopped, one line; empty when ok

  bool ok() const { return reason == StopReason::kNone; }
};

/// The one-line account of a status: "ok", or "failed at t = T s: NAME:
/// MESSAGE" with T to 6 significant digits (FormatNumber(time, 6), which is
/// what an std::ostream prints by default) and NAME = StopReasonName.
std::string FormatStatus(const Status& status);

}  // namespace stewart
