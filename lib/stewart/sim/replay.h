// The filter of a run alone, replayed on recorded measurements and leg
// forces (`stewart-run estimate`, stewart.estimate): the closed loop's
// estimator (sim/closed_loop.h) built and stepped exactly as in the loop, on
// a recording's y_k and u_k instead of the simulated ones, so that a trace's
// own y and u give back its x̂ bit for bit.
#pragma once

#include <optional>
#include <string>

#include "stewart/common/status.h"
#include "stewart/model/types.h"
#include "stewart/sim/sample.h"
#include "stewart/sim/scenario.h"

namespace stewart {

/// Measurements and leg forces of every sample of a recording, one row per
/// sample time.
struct Recording {
  Eigen::VectorXd t;  // N sample times (s), strictly increasing, on the grid k·Δt
  Eigen::MatrixXd y;  // N×9: l1..l6, rx, ry, rz (m); NaN where not measured
  Eigen::MatrixXd u;  // N×6: the leg forces applied over [t_k, t_k+1) (N)
  /// The true [q; q̇] at t_0, when the recording has it (a simulated trace):
  /// where initial.filter_from_truth starts the filter.
  std::optional<Vector12d> initial_truth;
  /// Names the recording in messages ("" for none), e.g. "rec.h5 run 'a'".
  std::string source;
  /// The columns of y and u as the recording names them, for messages:
  /// "y"/"u" (arrays, HDF5) or "l1".."u6" (CSV).
  bool csv_columns = false;
};

/// Throws std::invalid_argument, one line naming the column, unless `rec`
/// has N ≥ 1 rows in t, y (N×9) and u (N×6), t strictly increasing and on
/// the grid of `config`'s sample period (t_k = (m + k)·Δt for an integer m,
/// to 1e-9 relative; every sample: a recording kept every n-th sample is
/// refused as such), y and u without infinities, u finite, and, with
/// initial.filter_from_truth, initial_truth set.
void CheckRecording(const ScenarioConfig& config, const Recording& rec);

/// Outcome of ReplayFilter.
struct ReplayResult {
  Status status;     // ok, or the filter's failure (its time)
  long samples = 0;  // samples delivered to the sink
};

/// Validates `config` (throws InvalidParameter) and `rec` (CheckRecording),
/// builds the run's estimator as ClosedLoop does (from y_0, the design
/// model's hover forces and the believed sensors and actuator) and, for
/// k = 0 … N−1, predicts with u_{k−1} over Δt (k > 0) and updates with y_k,
/// delivering each sample to `sink` (may be null) with t, y, u, x_hat, P,
/// nis, nis_dof, leg_innovation, mode_probability and bias set, and the
/// plant's and controller's fields (chi, f, r, q_ref, u_ff, nees) NaN. A
/// failed prediction or update stops the replay, as it stops the loop (the
/// closed loop's other monitors need the truth and are not applied).
ReplayResult ReplayFilter(const ScenarioConfig& config, const Recording& rec, SampleSink* sink);

}  // namespace stewart
