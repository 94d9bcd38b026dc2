// The spec keys behind a pose or a geometry that cannot run: which key to
// name when the legs are degenerate at home (experiment/spec/validate.cc) or
// when a pose the run must pass through would stop it at its first sample
// (sim/pose_preflight.h), and a unit hint where the value given looks like
// millimetres for metres, degrees for radians or radians for degrees.
// Internal to experiment/spec/.
#pragma once

#include <string>

#include "stewart/experiment/spec/layers.h"
#include "stewart/sim/scenario.h"

namespace stewart::spec_detail {

/// Throws InvalidParameter naming the key most likely wrong when the home
/// pose of `params` (the keys under `prefix`: "platform" or "design") fails
/// with `problem` (the legs degenerate or ill-conditioned there): a given
/// radius or home pose whose value looks like millimetres, given joint angles
/// that look like radians, else the first given of the home pose, the joint
/// angles and the radii; the message ends with the unit hint, if any.
[[noreturn]] void FailGeometry(const std::string& prefix, const PlatformParameters& params,
                               const Layer& leaves, const std::string& problem);

/// Throws InvalidParameter naming the key behind the first pose of the run
/// that a run-time monitor would stop (FindPoseProblem): initial.pose, the
/// geometry keys of platform.* or design.* (as FailGeometry), or
/// reference.amplitude / reference.profile with the sample time. `config`
/// must be valid.
void CheckRunPoses(const ScenarioConfig& config, const Layer& leaves);

}  // namespace stewart::spec_detail
