// `stewart-run show` and the warnings printed before a run: what a spec will
// do, computed from the expanded spec alone (nothing is simulated).
#pragma once

#include <string>
#include <vector>

#include "stewart/experiment/spec.h"

namespace stewart {

/// The spec's warnings (spec.warnings: a --set every run overrides) and
/// those about its values: metrics.steady_from at or past the duration
/// (steady_angle_error is then NaN). One line each, without a prefix.
std::vector<std::string> SpecWarnings(const ExperimentSpec& spec);

/// What `stewart-run show` prints: the spec file, its name, the output path,
/// the table of runs / sweep points (position, name, seed, samples, swept
/// values), each run's estimated trace size and the total
/// (FormatTraceSizes, output_size.h) and, if `resolved`, the resolved YAML of
/// each base run (of its first point, for a sweep).
std::string FormatShow(const ExperimentSpec& spec, const std::string& output_path,
                       bool resolved = true);

/// What `stewart-run show --diff` prints after FormatShow without the
/// resolved YAML: for each base run (its first point, for a sweep) the keys
/// whose value differs from the defaults (KeysDifferingFromDefaults), one
/// `key: value` line each.
std::string FormatKeyDiffs(const ExperimentSpec& spec);

}  // namespace stewart
