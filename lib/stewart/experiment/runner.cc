// RunExperiment: the runs of a spec (or of its shard) on a pool of threads
// (runner_pool.h) into one trace, or point by point through a resume folder
// (runner_resume.h).
#include "stewart/experiment/runner.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

#include "stewart/common/user_error.h"
#include "stewart/experiment/output_size.h"
#include "stewart/experiment/runner_pool.h"
#include "stewart/experiment/runner_progress.h"
#include "stewart/experiment/runner_resume.h"
#include "stewart/experiment/runner_shard.h"
#include "stewart/experiment/runner_summary.h"
#include "stewart/io/hdf5_writer.h"

namespace stewart {

ExperimentOutcome RunExperiment(const ExperimentSpec& spec, const RunnerOptions& options,
                                const std::atomic<bool>* cancel) {
  using runner::Scheduler;
  const Shard shard = options.shard.value_or(Shard{});
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    throw UserError("shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) +
                    ": expected I/N with 0 <= I < N");
  }
  std::vector<const RunSpec*> runs;
  std::vector<std::size_t> positions;
  long total_samples = 0;
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    if (!InShard(spec, i, shard)) continue;
    runs.push_back(&spec.runs[i]);
    positions.push_back(i);
    total_samples += CountSamples(spec.runs[i].config);
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!options.resume_dir.empty()) {
    return runner::RunResumable(spec, options, positions, options.jobs > 0 ? options.jobs : cores,
                                cancel);
  }
  const int jobs =
      std::max(1, std::min(options.jobs > 0 ? options.jobs : cores, static_cast<int>(runs.size())));

  TraceFile::CheckWritable(options.output_path, options.overwrite);
  runner::RemoveDeadTemporaries(options);
  RequireRoomFor(spec, positions, options.shard, options.output_path, nullptr);
  TraceFile file(options.output_path, options.overwrite, spec.name, options.version);
  runner::WriteRootAttributes(spec, options.shard, &file);
  runner::Reporter reporter(options.out, options.progress, jobs > 1, runs.size(), total_samples);
  // A numerical failure ends that run only: its trace is kept up to the failure
  // (status "failed"), the other runs carry on, and the file is committed.
  Scheduler scheduler(runs, &file, &reporter, cancel);
  scheduler.Run(jobs);  // on an exception, the file's destructor removes the temporary

  ExperimentOutcome outcome;
  const bool signalled = cancel != nullptr && cancel->load();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Scheduler::End end = scheduler.ends()[i];
    if (end == Scheduler::End::kCompleted || (end == Scheduler::End::kStopped && signalled)) {
      outcome.runs.push_back(scheduler.outcomes()[i]);
    }
  }
  const bool all_completed = scheduler.AllCompleted();
  outcome.interrupted = signalled && !all_completed;
  if (all_completed) {
    if (spec.is_sweep) file.WriteSummary(runner::SweepSummary(spec, runs, scheduler.outcomes()));
    file.Commit();
    outcome.committed = true;
  } else {
    file.Abort();
  }
  return outcome;
}

}  // namespace stewart
