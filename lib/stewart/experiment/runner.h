// Runs an experiment spec: every run through the closed loop, its samples
// streamed to the HDF5 trace and to the metrics, a progress line on a
// terminal and a summary line per run at the end.
#pragma once

#include <atomic>
#include <ostream>
#include <string>
#include <vector>

#include "stewart/experiment/metrics.h"
#include "stewart/experiment/spec.h"

namespace stewart {

struct RunnerOptions {
  std::string output_path;     // the trace file (HDF5)
  bool overwrite = false;      // replace an existing output file
  bool progress = false;       // print a progress line per run (a terminal)
  std::ostream* out = nullptr; // progress and summary lines; null: silent
  std::string version;         // stored in the trace
};

/// What happened to one run.
struct RunOutcome {
  std::string name;
  RunStatus status;
  Metrics metrics;
  IntegratorCounters counters;
  long samples = 0;
  double wall_seconds = 0;
};

struct ExperimentOutcome {
  std::vector<RunOutcome> runs;
  bool committed = false;  // the output file is in place
  bool interrupted = false;
};

/// Runs every run of `spec` in order, writing `options.output_path` through a
/// temporary file that is renamed into place only when every run succeeded
/// (otherwise removed). Throws OutputError (io/hdf5_writer.h) before any
/// simulation when the output cannot be written.
ExperimentOutcome RunExperiment(const ExperimentSpec& spec, const RunnerOptions& options,
                                const std::atomic<bool>* cancel = nullptr);

/// One line with the headline metrics of a run.
std::string FormatSummaryLine(const RunOutcome& run);

}  // namespace stewart
