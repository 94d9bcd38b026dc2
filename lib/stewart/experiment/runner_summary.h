// Internal to the runner (runner.cc): the `/summary` table of a sweep and
// the root attributes of a trace.
#pragma once

#include <optional>
#include <vector>

#include "stewart/experiment/runner.h"
#include "stewart/io/hdf5_writer.h"

namespace stewart {
namespace runner_detail {

SummaryTable SweepSummary(const ExperimentSpec& spec, const std::vector<const RunSpec*>& runs,
                          const std::vector<RunOutcome>& outcomes);

void WriteRootAttributes(const ExperimentSpec& spec, const std::optional<Shard>& shard,
                         TraceFile* file);

}  // namespace runner_detail
}  // namespace stewart
