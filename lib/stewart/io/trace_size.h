// How large a trace file can grow, computed before any run from the
// writer's own dataset list and chunk layout (trace_columns.h,
// chunk_compressor.h), and how much room its file system has.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace stewart {

/// What one run (or sweep point) will write: the samples it keeps and the
/// lengths of its group's name and of its resolved spec (the `spec`
/// attribute).
struct RunSizePlan {
  long kept_rows = 0;
  std::size_t name_bytes = 0;
  std::size_t spec_bytes = 0;
};

/// An upper bound of the bytes the group of `run` adds to a trace file:
/// every dataset of the layout (the optional ones included) as chunks of
/// kTraceChunks.chunk_rows rows (fewer for a shorter run), each chunk its
/// uncompressed bytes plus the compressor's worst-case overhead, plus the
/// per-dataset and per-chunk overhead of HDF5's objects and chunk index,
/// the metrics subgroup (one scalar dataset per metric and counter) and the
/// group's attributes.
std::uint64_t RunBoundBytes(const RunSizePlan& run);

/// An upper bound of a whole trace file holding `runs`: RunBoundBytes of
/// each, the file's own structures, `root_text_bytes` of root attributes
/// (spec name, hash, shard marks) and, when `summary_row_bytes` > 0, a
/// `/summary` of runs.size() rows of at most that many bytes each.
std::uint64_t FileBoundBytes(const std::vector<RunSizePlan>& runs, std::size_t root_text_bytes,
                             std::size_t summary_row_bytes);

/// The bytes an unprivileged process may still write on the file system
/// holding `folder` (statvfs: f_bavail × f_frsize). Quotas it does not
/// report are not included; a file system that reports no size at all
/// gives the largest value. Throws OutputError naming the folder.
std::uint64_t FreeBytes(const std::string& folder);

}  // namespace stewart
