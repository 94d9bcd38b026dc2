// The runner's marks of an experiment in its trace (experiment/runner.h):
// the spec hash of every file, and the shard attributes of a shard's file.
#pragma once

#include <optional>

#include "stewart/experiment/runner.h"
#include "stewart/io/hdf5_writer.h"

namespace stewart::runner {

/// Writes the root attributes of a trace of `spec` (see root_attribute in
/// runner.h): spec_hash, and for a `shard` the shard marks.
void WriteRootAttributes(const ExperimentSpec& spec, const std::optional<Shard>& shard,
                         TraceFile* file);

}  // namespace stewart::runner
