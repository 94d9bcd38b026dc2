// The size of an experiment's output before it runs: an upper bound of the
// trace file (io/trace_size.h) for `show` and for the check that refuses an
// experiment its file system cannot hold.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stewart/experiment/runner.h"
#include "stewart/experiment/spec.h"

namespace stewart {

/// Samples run `run` keeps in its trace: ⌈samples / output.every⌉.
long KeptRows(const RunSpec& run);

/// An upper bound of the bytes of the group of `run` in a trace file.
std::uint64_t RunTraceBound(const RunSpec& run);

/// An upper bound of the trace file holding the runs at `positions` of
/// `spec.runs` (as a shard when `shard` is set), /summary and root
/// attributes included.
std::uint64_t TraceFileBound(const ExperimentSpec& spec, const std::vector<std::size_t>& positions,
                             const std::optional<Shard>& shard);

/// Before simulating: throws OutputError unless the output of the runs at
/// `positions` fits in the free space of the file system of `output_path`'s
/// folder: the trace file's bound, and with `resume_todo` (the positions of
/// the points a --resume run has yet to simulate) also their point files,
/// which the resume folder holds beside the final file until it is written.
/// The message names the output, the bound, the free space and
/// `output.every` as the way to thin the trace (with a value that would
/// fit, when one does).
void RequireRoomFor(const ExperimentSpec& spec, const std::vector<std::size_t>& positions,
                    const std::optional<Shard>& shard, const std::string& output_path,
                    const std::vector<std::size_t>* resume_todo);

/// For `stewart-run show`: each run's estimated trace size (the bound) and
/// the total of the file, and with --resume of the folder and the file.
std::string FormatTraceSizes(const ExperimentSpec& spec);

}  // namespace stewart
