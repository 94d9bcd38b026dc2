// Runs an experiment spec: its runs (or sweep points) on a pool of threads,
// each run's samples streamed to the HDF5 trace and to its metrics, a
// progress line on a terminal and a summary line per run; for a sweep, the
// `/summary` table at the end. `--shard I/N` runs one slice of the runs.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "stewart/common/status.h"
#include "stewart/experiment/spec.h"
#include "stewart/sim/metrics.h"

namespace stewart {

/// One of `count` disjoint slices of an experiment (`--shard index/count`):
/// the runs and sweep points of the whole experiment (every point of every
/// run, in spec order) whose position ≡ index (mod count), so that shards
/// differ in size by at most one point.
struct Shard {
  int index = 0;
  int count = 1;
};

/// Parses "I/N" (decimal integers, 0 ≤ I < N). Throws UserError
/// (common/user_error.h) with a one-line message naming the text otherwise.
Shard ParseShard(const std::string& text);

/// True if run `position` of `spec.runs` belongs to `shard`.
bool InShard(const ExperimentSpec& spec, std::size_t position, const Shard& shard);

/// A hash of the whole expanded experiment (the spec's name, then every
/// run's name and resolved YAML, and the digest of the CSV files it reads,
/// in spec order), as "fnv1a64:<16 hex digits>": equal for the shards of one
/// experiment, different as soon as a value (e.g. a --set) or a profile
/// file's content differs.
std::string ExperimentHash(const ExperimentSpec& spec);

/// Names of the root attributes RunExperiment writes besides `version` and
/// `spec_name` (io/hdf5_writer.h).
namespace root_attribute {
/// Every file: ExperimentHash() of the whole experiment (string).
inline constexpr char kSpecHash[] = "spec_hash";
/// The shard marks, only in a shard's file (`merge` leaves them out):
/// I and N of `--shard I/N` (int64), the number of runs or sweep points of
/// the whole experiment (int64), and their names in spec order, one a line.
inline constexpr char kShardIndex[] = "shard_index";
inline constexpr char kShardCount[] = "shard_count";
inline constexpr char kShardTotalPoints[] = "shard_total_points";
inline constexpr char kShardAllPoints[] = "shard_all_points";
}  // namespace root_attribute

struct RunnerOptions {
  std::string output_path;      // the trace file (HDF5)
  bool overwrite = false;       // replace an existing output file
  bool progress = false;        // draw a progress line (a terminal)
  std::ostream* out = nullptr;  // progress and summary lines; null: silent
  std::string version;          // stored in the trace
  /// Runs simulated at once, each on its own thread; 0: the number of cores
  /// (std::thread::hardware_concurrency()). The numbers do not depend on it.
  int jobs = 0;
  /// Run only this slice of the runs, and mark the file as that shard.
  std::optional<Shard> shard;
  /// --resume: when not empty, the folder of finished points (one file per
  /// point, "<position>.h5", each committed as its run ends). Points found
  /// there (of the same experiment: same spec_hash) are not simulated again;
  /// once every point is there the output is assembled from them (the same
  /// datasets as an uninterrupted run) and the folder is removed.
  std::string resume_dir;
  /// Receives, before any simulation, one line about the temporaries of
  /// dead runs found beside the output (and in the resume folder): removed,
  /// or kept and why (io/stale_temporaries.h). Null: not reported.
  std::function<void(const std::string&)> note;
};

/// The resume folder of `output_path`: "<folder>/.<basename>.resume".
std::string ResumeFolder(const std::string& output_path);

/// What happened to one run.
struct RunOutcome {
  std::string name;
  std::string label;  // a sweep point's swept values ("sensors.point_std=0.02 seed=2"), else empty
  Status status;
  /// What the summary line leads with (FormatSummaryLine): the tracking
  /// errors for a run with a reference (reference.path not hold), the
  /// hypothesis changes for mh-ekf.
  bool tracking = false;
  bool multiple_hypothesis = false;
  Metrics metrics;
  IntegratorCounters counters;
  long samples = 0;
  double wall_seconds = 0;
  /// A point kept from an earlier, interrupted run (--resume): its metrics
  /// and counters as read back from its file (then `metrics` and `counters`
  /// are not set), in the order of Metrics::Named() and
  /// IntegratorCounters::Named().
  bool resumed = false;
  std::vector<std::pair<std::string, double>> stored_metrics;
  std::vector<std::pair<std::string, long>> stored_counters;
};

struct ExperimentOutcome {
  /// The runs that ran to their end or failed numerically, in spec order
  /// (after an interruption also the runs it stopped).
  std::vector<RunOutcome> runs;
  bool committed = false;  // the output file is in place
  bool interrupted = false;
};

/// Runs the runs of `spec` (those of `options.shard` only, if set) on
/// `options.jobs` threads, writing `options.output_path` through a temporary
/// file renamed into place at the end. Each run is simulated exactly as it
/// would be alone; a thread takes the next run in spec order and creates its
/// group at once, so the groups are created in spec order. A summary line is
/// printed as each run ends (completion order); with more than one run in
/// flight, the progress line counts points done / total with elapsed time and
/// ETA instead of one run's simulated time.
///
/// A numerical failure (a status not ok, sim/closed_loop.h) ends that run
/// only, with or without a sweep: its group keeps the samples up to the
/// failure and is marked status "failed" with status_quantity, status_time
/// and message; the other runs carry on and the file is committed. In a
/// sweep, `/summary` (one row per point, written after every point ran) has
/// status_ok = 0 for the failed points. A signal (`cancel`) stops every run
/// at its next sample and removes the file (with --resume, the points
/// finished before stay in the resume folder).
///
/// Before any simulation it removes the temporaries of dead runs beside the
/// output (and in the resume folder; see RunnerOptions::note), then checks
/// that an upper bound of the output fits in the free space of its file
/// system (experiment/output_size.h).
///
/// Throws OutputError (io/hdf5_writer.h) before any simulation when the
/// output cannot be written or may not fit, UserError for a bad
/// shard; an exception from a run (e.g. a write failure) stops the others,
/// removes the file and is rethrown.
ExperimentOutcome RunExperiment(const ExperimentSpec& spec, const RunnerOptions& options,
                                const std::atomic<bool>* cancel = nullptr);

/// One line with the headline metrics of a run, picked by name from
/// Metrics::Named(): peak_z, peak_theta_y, force_settle_time; then the
/// tracking errors (rms_tracking_position_error, rms_tracking_angle_error)
/// for a tracking run, else steady_angle_error; mean_nees; for mh-ekf,
/// mode_switches where the metrics have it, else false_alarms; then the
/// samples, the wall time and, for a failed run, why.
std::string FormatSummaryLine(const RunOutcome& run);

}  // namespace stewart
