// The HDF5 trace file of an experiment (the trace layout of the README) and
// a reader for it. HDF5 stays behind a pImpl: only hdf5_writer.cc includes
// its headers, so users of this header depend on Eigen and the sim headers
// alone.
//
// Layout written here (a contract: scripts and plots depend on these names):
//   /                 attributes `version`, `spec_name` (the runner adds
//                     `spec_hash` and, in a shard, the shard marks: see
//                     experiment/runner.h)
//   /<run>            one group per run ('/' in a run name nests groups);
//                     attributes `spec` (resolved YAML), `seed` (uint64),
//                     `version`, `status` ("ok" | "failed"), `message`,
//                     and also `output_every` (int64), `status_quantity`
//                     (string), `status_time` (float64, s).
//     t (N), q, qdot (N×6), x_hat, P_diag (N×18), y (N×9), u, u_ff (N×6),
//     f, r (N×3), nis (N): float64, chunked, shuffled and deflated (level 1),
//     rows = kept samples, each with a string attribute `units` and, the
//     N×k ones, `columns` (one name per column, ", "-separated).
//     Every group tracks and indexes the creation order of its links (runs
//     and datasets are listed in the order written: spec order).
//     mode_probability (N×2, mh-ekf runs only): the hypothesis
//     probabilities, columns "no_force, force".
//     metrics/        one scalar float64 dataset per Metrics::Named() entry
//                     and one scalar int64 dataset per integrator counter,
//                     each with `units`.
//   /summary          optional compound table, one row per sweep point
//                     (string, float64 and int64 columns: SummaryTable).
//
// Write failures (a full disk, an I/O error) throw OutputError and never
// crash or print. A failure that leaves the file unable to flush makes it
// "broken": its temporary is removed at once, every later write and Commit()
// throw OutputError naming the first failure, and only Abort() (or the
// destructor) remains. (This also works around HDF5 1.10 crashing at exit
// after a close whose flush failed: see TraceFile::Impl in the .cc.)
//
// Thread-safety: the HDF5 library on this machine is built without thread
// safety, so every HDF5 call made through this header (TraceFile, RunWriter,
// TraceReader, in any number of objects) is serialised by one process-wide
// mutex. Each object may therefore be used from any thread, and several
// RunWriters of one TraceFile may be fed concurrently, each by one thread
// (the run it records: a RunWriter's OnSample/Finish/destructor must not
// race with each other). Commit() and Abort() close every live RunWriter:
// call them once the runs' threads are done with their writers.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stewart/sim/metrics.h"
#include "stewart/sim/closed_loop.h"
#include "stewart/sim/cvode_plant.h"

namespace stewart {

/// A failure to check, write, commit or read an output file: one line naming
/// the path (and, for HDF5 failures, the innermost HDF5 error message).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The `/summary` table: one row per sweep point. String cells (the run
/// name, swept values that are not numbers) become fixed-length UTF-8
/// strings, numbers float64, integers (sweep_index, status_ok, counters)
/// int64; h5py reads the table as a structured array. Columns are written in
/// the order `order` (every column name once) or, when it is empty, string,
/// then integer, then number columns.
struct SummaryTable {
  std::vector<std::string> string_columns;
  std::vector<std::string> number_columns;
  std::vector<std::string> integer_columns;
  std::vector<std::vector<std::string>> strings;  // [row][string column]
  std::vector<std::vector<double>> numbers;       // [row][number column]
  std::vector<std::vector<std::int64_t>> integers;  // [row][integer column]; may be empty
                                                    // when there are no integer columns
  std::vector<std::string> order;  // file order of the columns; empty: see above

  /// Number of rows (strings.size(), which must equal numbers.size()).
  std::size_t rows() const { return strings.size(); }
};

class RunWriter;

/// An output file written to a temporary path in the target's folder
/// ("<folder>/.<basename>.tmp.<pid>.<n>") and renamed into place by Commit(),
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

  /// Starts the run group `group` (e.g. "hover" or "circle/3"; intermediate
  /// groups are created) with attributes `spec` = `resolved_yaml`, `seed`,
  /// `version`, `output_every` = `every` and, until RunWriter::Finish, status
  /// "failed" with message "incomplete: the run did not finish". Returns a
  /// sink that keeps every sample whose index k satisfies k % every == 0,
  /// buffering up to 1024 rows and appending them to extendible chunked
  /// datasets, so memory does not grow with the run. The returned writer
  /// shares ownership of the file's state: it may outlive this TraceFile, but
  /// once the file is committed or aborted its calls throw OutputError.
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
  /// kept at temporary_path() and the OutputError says so. Throws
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

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

/// Streams the samples of one run into its group (see TraceFile::BeginRun).
/// Destroying a writer without Finish() flushes its buffered rows (errors
/// ignored) and leaves the status "failed"/"incomplete".
class RunWriter : public SampleSink {
 public:
  ~RunWriter() override;
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  /// Keeps `s` if s.index % every == 0. Throws OutputError if writing fails
  /// (then the run refuses further samples, and its `message` says why when
  /// the file is still writable) or the file is closed, std::logic_error
  /// after Finish().
  void OnSample(const Sample& s) override;

  /// Flushes the buffered rows and writes the `metrics` subgroup (metrics and
  /// integrator counters), `status`, `message`, `status_quantity` and
  /// `status_time`. A failed status with an empty message gets the message
  /// "<quantity> failed at t = <time> s". Throws OutputError, or
  /// std::logic_error when called twice.
  void Finish(const Metrics& metrics, const IntegratorCounters& counters, const RunStatus& status);

  /// Samples kept so far (written or buffered).
  long rows() const;
  /// The run's group path, as given to BeginRun.
  const std::string& group() const;

  struct State;

 private:
  friend class TraceFile;
  explicit RunWriter(std::shared_ptr<State> state);
  std::shared_ptr<State> state_;
};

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
  std::vector<std::string> ListChildren(const std::string& group, bool creation_order = false) const;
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

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace stewart
