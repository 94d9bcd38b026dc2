#include "stewart/sim/pose_preflight.h"

#include <algorithm>
#include <cmath>

#include "stewart/sim/closed_loop.h"
#include "stewart/sim/reference.h"
#include "stewart/sim/sample_monitor.h"
#include "stewart/sim/validity_monitor.h"

namespace stewart {
namespace {

// The true-pose checks of one sample (the run's own, SampleMonitor::CheckTruth)
// of `pose` at rest at time t.
Status CheckPose(const SampleMonitor& monitor, const Vector6d& pose, double t) {
  Sample s;
  s.t = t;
  s.chi.setZero();
  s.chi.head<6>() = pose;
  return monitor.CheckTruth(s);
}

// Whether the reference poses from sample k on repeat those already checked:
// a sinusoid once a whole number of its periods spans k samples (up to 1e-9
// of a period: the same phases again), a profile once t_k reaches its last
// knot (the last pose held).
bool ReferenceRepeats(const ReferenceOptions& reference, long k, double dt) {
  const double t = static_cast<double>(k) * dt;
  if (reference.path == ReferenceOptions::Path::kProfile) {
    return k > 0 && static_cast<double>(k - 1) * dt >= reference.profile->t.back();
  }
  const double cycles = reference.frequency * t;
  return k > 0 && std::fabs(cycles - std::round(cycles)) < 1e-9;
}

// A profile holds its first pose until its first knot: the first sample to
// check after sample 0 (at most `samples`, the run's count).
long FirstMovingSample(const ReferenceOptions& reference, double dt, long samples) {
  if (reference.path != ReferenceOptions::Path::kProfile) return 1;
  const double first = std::floor(reference.profile->t.front() / dt);
  if (!(first < static_cast<double>(samples))) return samples;
  return std::max(1L, static_cast<long>(first));
}

}  // namespace

std::optional<PoseProblem> FindPoseProblem(const ScenarioConfig& config) {
  const PlatformModel truth(config.platform);
  const PlatformModel design(config.DesignPlatform());
  const SampleMonitor truth_monitor(truth, config);
  const bool initial_given = !config.initial.pose.array().isNaN().all();
  const Vector6d start = initial_given ? config.initial.pose : truth.home();
  const PoseSource start_source =
      initial_given ? PoseSource::kInitialPose : PoseSource::kPlatformHome;
  const PoseSource design_source =
      config.design ? PoseSource::kDesignHome : PoseSource::kPlatformHome;

  if (Status s = CheckPose(truth_monitor, start, 0.0); !s.ok()) {
    return PoseProblem{start_source, start, s};
  }
  // The design home: where the controller drives the truth (the reference
  // of a hold), where the filter starts, where B(q̂) of the design is used.
  if (Status s = CheckPose(truth_monitor, design.home(), 0.0); !s.ok()) {
    return PoseProblem{design_source, design.home(), s};
  }
  if (config.design) {
    const SampleMonitor design_monitor(design, config);
    if (Status s = CheckPose(design_monitor, design.home(), 0.0); !s.ok()) {
      return PoseProblem{PoseSource::kDesignHome, design.home(), s, /*design_model=*/true};
    }
  }
  if (!config.initial.filter_from_truth) {
    Vector18d prior = Vector18d::Zero();
    prior.head<6>() = design.home();
    if (Status s = CheckEstimateValidity(config.monitor, prior, 0.0); !s.ok()) {
      return PoseProblem{design_source, design.home(), s};
    }
  }
  // The reference at every sample time the run has (exact for combined
  // phases, whatever a profile does between its knots), each distinct pose
  // once: a sinusoid's samples repeat after a whole number of periods, a
  // profile holds its end poses.
  const ReferenceTrajectory reference(config.reference, design.home());
  if (reference.holds()) return std::nullopt;
  const long samples = CountSamples(config);
  const double dt = config.sample_period;
  for (long k = 0; k < samples && !ReferenceRepeats(config.reference, k, dt);
       k = k == 0 ? FirstMovingSample(config.reference, dt, samples) : k + 1) {
    const double t = static_cast<double>(k) * dt;
    const Vector6d q_ref = reference.At(t).q;
    if (Status s = CheckPose(truth_monitor, q_ref, t); !s.ok()) {
      return PoseProblem{PoseSource::kReference, q_ref, s};
    }
  }
  return std::nullopt;
}

}  // namespace stewart
