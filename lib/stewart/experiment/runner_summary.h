// The `/summary` table of a sweep (experiment/runner.h): one row per point,
// its swept values, status and metrics.
#pragma once

#include <vector>

#include "stewart/experiment/runner.h"
#include "stewart/io/hdf5_writer.h"

namespace stewart::runner {

/// `/summary` of a sweep: one row per point of `runs` (with its outcome at
/// the same position of `outcomes`), in their order. The column types depend
/// on the whole experiment only, so that shards agree: a swept key's values
/// are integers when every value of the whole experiment is an integer
/// literal, numbers when every value is a finite number, else their YAML
/// text (vectors, strings); metrics that count samples are integers. Every
/// column has its unit (SummaryTable::units): a swept key's (`keys`), a
/// metric's (sim/metric_units.h), "1" for indices, flags and counters, ""
/// for the run names.
SummaryTable SweepSummary(const ExperimentSpec& spec, const std::vector<const RunSpec*>& runs,
                          const std::vector<RunOutcome>& outcomes);

}  // namespace stewart::runner
