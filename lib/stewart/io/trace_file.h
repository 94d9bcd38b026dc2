// The trace file being written: a temporary file renamed into place by
// Commit(), its run groups (RunWriter) and the other objects of the layout
// (hdf5_writer.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "stewart/io/output_error.h"
#include "stewart/io/run_writer.h"
#include "stewart/io/summary_table.h"

namespace stewart {

/// An output file written to a temporary path in the target's folder
/// ("<folder>/.<basename>.tmp.<host>.<pid>.<start>.<n>": the host, the
/// process and its start time, so that a later run can tell a dead run's
/// temporary, see stale_temporaries.h) and renamed into place by Commit(),
/// so that the target is never seen half-written. An uncommitted file is
/// removed by Abort(), by the destructor, or by RemoveAllTemporaries() from a
/// signal handler.
class TraceFile {
 public:
  /// Checks, before any simulation, that `path` can be written: it is not
  /// empty, its folder exists, is a folder and is writable, `path` is not a
  /// folder, and `path` does not exist unless `overwrite`. Throws OutputError
  /// with a one-line message naming the path.
  static void CheckWritable(const std::string& path, bool overwrite);

  /// Runs CheckWritable(path, overwrite), then creates the temporary file and
  /// writes the root attributes `version` and `spec_name`. Throws OutputError.
  TraceFile(const std::string& path, bool overwrite, const std::string& spec_name,
            const std::string& version);
  /// If not committed, closes and removes the temporary file (never throws).
  ~TraceFile();
  TraceFile(const TraceFile&) = delete;
  TraceFile& operator=(const TraceFile&) = delete;
  TraceFile(TraceFile&&) = delete;
  TraceFile& operator=(TraceFile&&) = delete;

  /// The target path given to the constructor.
  const std::string& path() const;
  /// Where the file is written until Commit().
  const std::string& temporary_path() const;
  /// True once Commit() succeeded.
  bool committed() const;
  /// Where the complete file was kept when Commit() could not move it into
  /// place (path() appeared meanwhile): "<path without .h5>.kept.<host>.
  /// <pid>.<start>.h5", or temporary_path() when even that rename failed;
  /// empty otherwise.
  const std::string& kept_path() const;

  /// Starts the run group `group` (e.g. "hover" or "circle/3"; intermediate
  /// groups are created) with attributes `spec` = `resolved_yaml`, `seed`,
  /// `version`, `output_every` = `every` and, until RunWriter::Finish, status
  /// "failed" with message "incomplete: the run did not finish". Returns a
  /// sink that keeps every sample whose index k satisfies k % every == 0,
  /// buffering up to a chunk of rows (kTraceChunks.chunk_rows, 1024) and
  /// appending them to extendible chunked datasets, so memory does not grow
  /// with the run. The returned writer shares ownership of the file's state:
  /// it may outlive this TraceFile, but once the file is committed or
  /// aborted its calls throw OutputError.
  /// Throws std::invalid_argument if `every` < 1 or `group` is not a valid
  /// name (empty, empty or "."/".." components), OutputError if the group
  /// already exists or HDF5 fails.
  std::unique_ptr<RunWriter> BeginRun(const std::string& group, const std::string& resolved_yaml,
                                      std::uint64_t seed, int every);

  /// Writes `/summary`. Throws std::invalid_argument if a row's sizes do not
  /// match the columns or a column name is empty or repeated, OutputError if
  /// `/summary` exists or HDF5 fails.
  void WriteSummary(const SummaryTable& table);

  /// Writes `m` as a rows×cols float64 dataset at `path` (e.g. "/analysis/K";
  /// intermediate groups are created) with attribute `units` and, when
  /// `columns` is not empty, attribute `columns` (one name per column,
  /// ", "-separated).
  /// Throws OutputError if the object exists or HDF5 fails.
  void WriteMatrix(const std::string& path, const Eigen::MatrixXd& m, const std::string& units,
                   const std::string& columns = "");
  /// The same as int64 (tables of counts, e.g. ranks).
  void WriteIntegerMatrix(const std::string& path,
                          const Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic>& m,
                          const std::string& units, const std::string& columns = "");

  /// Writes a scalar float64 (WriteScalar) or int64 (WriteInteger) dataset at
  /// `path` with attribute `units` (e.g. an analysis' rank). Throws
  /// OutputError.
  void WriteScalar(const std::string& path, double value, const std::string& units);
  void WriteInteger(const std::string& path, std::int64_t value, const std::string& units);

  /// Writes `text` as a scalar variable-length UTF-8 string dataset at `path`
  /// (e.g. "/analysis/table1" holding Markdown). Throws OutputError.
  void WriteString(const std::string& path, const std::string& text);

  /// Sets (creating or replacing) the string attribute `name` of the group or
  /// dataset `object` ("/" for the root; e.g. the root's `spec_hash`).
  /// Throws OutputError if the object is missing or HDF5 fails.
  void WriteStringAttribute(const std::string& object, const std::string& name,
                            const std::string& value);
  /// The same for a scalar int64 attribute (e.g. the root's `shard_index`).
  void WriteIntegerAttribute(const std::string& object, const std::string& name,
                             std::int64_t value);

  /// Copies the object (group with everything below it, or dataset) at
  /// `source_object` of the HDF5 file `source_file` to `target_object` here
  /// (intermediate groups are created). For `merge`. Throws OutputError.
  void CopyFrom(const std::string& source_file, const std::string& source_object,
                const std::string& target_object);

  /// Flushes the rows buffered by live RunWriters (their status stays as it
  /// is: "failed"/"incomplete" unless finished), closes the file, syncs it to
  /// disk and renames it into place atomically. Without `overwrite`, refuses
  /// to replace a target that appeared meanwhile: then the complete file is
  /// kept at kept_path() (a name that no clean-up of temporaries removes)
  /// and the OutputError says so. Throws
  /// OutputError; a second call, a call after Abort() or on a broken file
  /// throws OutputError too (the file is then still uncommitted: Abort()).
  void Commit();

  /// Closes and removes the temporary file. Idempotent; does nothing after a
  /// successful Commit(). Never throws.
  void Abort() noexcept;

  /// Unlinks every temporary file of every live TraceFile in the process.
  /// Async-signal-safe (only unlink() on paths kept in a fixed buffer): meant
  /// for a SIGINT/SIGTERM handler before the process exits. HDF5 handles are
  /// left alone, so the TraceFiles must not be used afterwards.
  static void RemoveAllTemporaries() noexcept;

  /// Whether any HDF5 file of the process is open (a TraceFile, a
  /// TraceReader, an analysis file, or a count HDF5 cannot give). When none
  /// is, HDF5's exit-time teardown has nothing to write.
  static bool AnyFileOpen() noexcept;

  struct Impl;  // trace_file_impl.h

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace stewart
