// The poses a run is known to pass through before it starts, checked against
// the limits its monitors apply at every sample (sim/sample_monitor.h,
// sim/validity_monitor.h): the true platform at its start pose, the true and
// the design platform at the design's home (the controller's operating point,
// the reference of a hold and the filter's prior), and the true platform at
// the reference pose of every sample time. A pose that fails here would stop
// the run at that sample as a numerical failure; the spec reader reports it
// as bad input instead (experiment/spec/validate.h).
#pragma once

#include <optional>

#include "stewart/common/status.h"
#include "stewart/model/types.h"
#include "stewart/sim/scenario.h"

namespace stewart {

/// Which setting put the platform at the pose that failed.
enum class PoseSource {
  kPlatformHome,  // platform.home: the start pose (no initial.pose) or the design home (no design)
  kInitialPose,   // initial.pose
  kDesignHome,    // design.home as given (or inherited) by a design model
  kReference,     // the reference pose at some sample time (reference.path not hold)
};

/// A pose that a run-time monitor would stop, and the monitor's status
/// (its reason and message; `time` the sample time of the pose).
struct PoseProblem {
  PoseSource source;
  Vector6d pose;
  Status status;
  /// The design platform failed (its own legs, stroke and conditioning at
  /// its home), not the simulated one.
  bool design_model = false;
};

/// The first problem in the order above, or none. `config` must be valid
/// (ScenarioConfig::Validate). Costs one SampleMonitor::CheckTruth (about a
/// microsecond) per distinct reference pose of the run's samples: at most
/// one period of a sinusoid (2000 samples at 0.5 Hz and 1 ms, when its
/// periods span whole samples), the knots' span of a profile; a few for a
/// hold.
std::optional<PoseProblem> FindPoseProblem(const ScenarioConfig& config);

}  // namespace stewart
