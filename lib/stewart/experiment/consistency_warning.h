// The warning a run prints when its filter is inconsistent (doc/model.md
// "Divergence and consistency"): inconsistency is reported, not fatal.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "stewart/experiment/runner.h"

namespace stewart {

/// The rule: a run is inconsistent when its metric nis_above_999 (the
/// fraction of NIS above χ²'s 99.9 % quantile) exceeds this, ten times what
/// a consistent filter gives.
inline constexpr double kInconsistentNisFraction = 0.01;

/// One line (without the program's prefix) naming the runs whose filter is
/// inconsistent by that rule, with the fraction and mean NIS of the first;
/// none when no run is. Runs that failed are left out (their status says
/// more). Reads resumed points' stored metrics.
std::optional<std::string> InconsistencyWarning(const std::vector<RunOutcome>& runs);

}  // namespace stewart
