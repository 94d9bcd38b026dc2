// Reads a trace file back (the layout of hdf5_writer.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stewart/io/output_error.h"
#include "stewart/io/summary_table.h"

namespace stewart {

/// Reads a trace file back (tests, `merge`). Paths are absolute or relative
/// to the root ("hover/t" == "/hover/t"). Every method throws OutputError
/// naming the file and object when the object is missing or of another kind.
class TraceReader {
 public:
  /// Opens `path` read-only. Throws OutputError if it is missing or not HDF5.
  explicit TraceReader(const std::string& path);
  ~TraceReader();
  TraceReader(const TraceReader&) = delete;
  TraceReader& operator=(const TraceReader&) = delete;

  /// Group paths (without the leading '/', e.g. "circle/3") holding a `t`
  /// dataset, in name order, depth first.
  std::vector<std::string> ListRuns() const;
  /// Names of the objects directly under group `group`, in name order or,
  /// with `creation_order` and a group that tracks it (every group written
  /// here), in the order they were created.
  std::vector<std::string> ListChildren(const std::string& group,
                                        bool creation_order = false) const;
  /// True if `path` names an object (group or dataset).
  bool Exists(const std::string& path) const;
  /// True if `path` names a dataset.
  bool IsDataset(const std::string& path) const;
  /// True if `object` has an attribute `name`.
  bool HasAttribute(const std::string& object, const std::string& name) const;

  /// A numeric dataset as float64: rank 0 → 1×1, rank 1 (N) → N×1,
  /// rank 2 (N×C) → N×C.
  Eigen::MatrixXd ReadDataset(const std::string& path) const;
  /// Dimensions of a dataset (empty for a scalar).
  std::vector<std::uint64_t> ReadShape(const std::string& path) const;
  /// The `units` attribute of `path`.
  std::string ReadUnits(const std::string& path) const;
  /// A scalar numeric dataset as float64.
  double ReadScalar(const std::string& path) const;
  /// A scalar integer dataset (e.g. metrics/steps).
  std::int64_t ReadInteger(const std::string& path) const;
  /// A scalar string dataset (WriteString).
  std::string ReadString(const std::string& path) const;

  /// A string attribute of a group or dataset ("/" for the root).
  std::string ReadStringAttribute(const std::string& object, const std::string& name) const;
  /// An unsigned integer attribute (e.g. the run's `seed`).
  std::uint64_t ReadUint64Attribute(const std::string& object, const std::string& name) const;
  /// A numeric attribute as float64 (e.g. `status_time`).
  double ReadNumberAttribute(const std::string& object, const std::string& name) const;

  /// `/summary` (or another compound table written by WriteSummary): string
  /// members go to string_columns, integer members to integer_columns,
  /// floating-point members to number_columns; `order` is the file's order.
  SummaryTable ReadSummary(const std::string& path = "/summary") const;

  struct Impl;  // trace_reader.cc

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace stewart
