// RunExperiment with --resume (experiment/runner.h): every point into its
// own file of the resume folder, committed as it ends; the points found there
// are kept, and the output is assembled from the folder once every point is.
#pragma once

#include <atomic>
#include <cstddef>
#include <vector>

#include <string>

#include "stewart/experiment/runner.h"
#include "stewart/io/trace_reader.h"

namespace stewart::runner {

/// The first metric or integrator counter of today's layout (Metrics::Named,
/// IntegratorCounters::Named) missing from `group`/metrics of the file
/// `reader` reads, "" when none is: a file of an older stewart-run, which
/// resume and merge refuse rather than mix layouts.
std::string MissingMetric(const TraceReader& reader, const std::string& group);

/// Removes the temporaries of dead runs beside options.output_path and, with
/// --resume, in options.resume_dir, telling options.note what was found.
void RemoveDeadTemporaries(const RunnerOptions& options);

/// Runs the points at `positions` of `spec.runs` on `jobs` threads through
/// options.resume_dir (see RunnerOptions::resume_dir).
ExperimentOutcome RunResumable(const ExperimentSpec& spec, const RunnerOptions& options,
                               const std::vector<std::size_t>& positions, int jobs,
                               const std::atomic<bool>* cancel);

}  // namespace stewart::runner
