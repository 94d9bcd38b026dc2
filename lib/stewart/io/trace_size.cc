#include "stewart/io/trace_size.h"

#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <limits>
#include <string>

#include "stewart/io/chunk_compressor.h"
#include "stewart/io/message_text.h"
#include "stewart/io/object_path.h"
#include "stewart/io/output_error.h"
#include "stewart/io/output_path.h"
#include "stewart/io/trace_columns.h"
#include "stewart/sim/metric_units.h"
#include "stewart/sim/metrics.h"

namespace stewart {

using namespace io_detail;

namespace {

// HDF5's structures (the 1.8 file format, trace_file.cc). A chunked
// dataset's chunks are indexed by a version-1 B-tree whose nodes are
// allocated whole: 2K children (kChunkIndexHalfWidth), each key 8 bytes of
// chunk size and filter mask plus 8 a dimension and one for the element
// offset, 24 bytes of node header and sibling addresses.
constexpr std::uint64_t kChunkChildren = 2 * std::uint64_t{kChunkIndexHalfWidth};
std::uint64_t ChunkIndexNodeBytes(int rank) {
  const std::uint64_t key = 8 + 8 * static_cast<std::uint64_t>(rank + 1);
  return 24 + kChunkChildren * 8 + (kChunkChildren + 1) * key;
}
// Up to 2K chunks fit the root node. Past that, nodes split (HDF5's split
// ratios leave a node at least a tenth full, and at least one child) and
// internal nodes appear, no more of them than leaves.
std::uint64_t ChunkIndexBytes(int rank, std::uint64_t chunks) {
  if (chunks <= kChunkChildren) return ChunkIndexNodeBytes(rank);
  const std::uint64_t tenth = std::max<std::uint64_t>(1, kChunkChildren / 10);
  return ChunkIndexNodeBytes(rank) * (1 + 2 * ((chunks + tenth - 1) / tenth));
}

// Per object: its object header (dataspace, type, layout, filters, fill
// value, attribute messages, continuation), its link in the parent group's
// dense storage (fractal heap and two v2 B-tree records) and the global
// heap's share of its variable-length string attributes (a collection holds
// many), besides the text of the name and the attributes themselves.
constexpr std::uint64_t kObjectBytes = 1024;
// A group: its header, its link and name indices and their heaps, and the
// global heap collection of its variable-length attributes (4 KiB at least).
constexpr std::uint64_t kGroupBytes = 6 * 1024;
// A variable-length string attribute stores its text in a global heap
// collection, which may be copied when the collection grows.
constexpr std::uint64_t kTextCopies = 2;
// The superblock, the root group and its indices, the free space that
// HDF5's metadata and raw-data aggregators (2 KiB blocks) may leave behind.
constexpr std::uint64_t kFileBytes = 16 * 1024;
// /summary: its compound type (a member name and type per column), header,
// and one contiguous block of rows.
constexpr std::uint64_t kSummaryBytes = 16 * 1024;

std::uint64_t Length(const char* text) {
  return text == nullptr ? 0 : std::char_traits<char>::length(text);
}

}  // namespace

std::uint64_t RunBoundBytes(const RunSizePlan& run) {
  const std::uint64_t rows = static_cast<std::uint64_t>(std::max(0L, run.kept_rows));
  const std::uint64_t chunk_rows = std::min<std::uint64_t>(kTraceChunks.chunk_rows, rows);
  const std::uint64_t chunks = chunk_rows == 0 ? 0 : (rows + chunk_rows - 1) / chunk_rows;
  std::uint64_t total = kGroupBytes + run.name_bytes + kTextCopies * run.spec_bytes;
  for (const ColumnSpec& column : kColumns) {  // every dataset, the optional ones too
    const std::uint64_t width = static_cast<std::uint64_t>(column.width);
    const std::uint64_t values = chunk_rows * width;
    const std::uint64_t last_rows = chunks == 0 ? 0 : rows - (chunks - 1) * chunk_rows;
    const std::uint64_t data =
        chunks == 0 ? 0
                    : (chunks - 1) * CompressedChunkBound(values, values, kTraceChunks) +
                          CompressedChunkBound(values, last_rows * width, kTraceChunks);
    total += data + ChunkIndexBytes(column.rank1 ? 1 : 2, chunks) + kObjectBytes +
             Length(column.name) + kTextCopies * (Length(column.units) + Length(column.columns));
  }
  // The metrics subgroup: one scalar dataset with `units` per metric and
  // integrator counter.
  total += kGroupBytes;
  for (const auto& [name, value] : Metrics{}.Named()) {
    total += kObjectBytes + name.size() + kTextCopies * MetricUnit(name).size();
  }
  for (const auto& [name, value] : IntegratorCounters{}.Named()) {
    total += kObjectBytes + name.size() + kTextCopies;
  }
  return total;
}

std::uint64_t FileBoundBytes(const std::vector<RunSizePlan>& runs, std::size_t root_text_bytes,
                             std::size_t summary_row_bytes) {
  std::uint64_t total = kFileBytes + kTextCopies * root_text_bytes;
  if (summary_row_bytes > 0) total += kSummaryBytes + summary_row_bytes * runs.size();
  for (const RunSizePlan& run : runs) total += RunBoundBytes(run);
  return total;
}

std::uint64_t FreeBytes(const std::string& folder) {
  struct statvfs fs {};
  if (::statvfs(folder.c_str(), &fs) != 0) {
    throw OutputError("cannot tell the free space of the file system of " + Quote(folder) + ": " +
                      ErrnoText(errno));
  }
  // A file system that reports no size at all (some FUSE ones) says nothing
  // about its room: only a failed write can tell.
  if (fs.f_blocks == 0) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(fs.f_bavail) * static_cast<std::uint64_t>(fs.f_frsize);
}

}  // namespace stewart
