// The runner's pool of threads (experiment/runner.h): each thread takes the
// next run in spec order, streams its samples to its trace and metrics, and
// records its outcome.
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <string>
#include <vector>

#include "stewart/experiment/runner.h"
#include "stewart/experiment/runner_progress.h"
#include "stewart/io/hdf5_writer.h"

namespace stewart::runner {

/// A sweep point's swept values, "key=value" joined by spaces
/// ("sensors.point_std=0.02 seed=2"); "" for a run without.
std::string PointLabel(const RunSpec& run);

/// Forwards a run's samples to its trace and metrics, reports progress every
/// 64 samples, and turns an external cancel into the experiment's stop flag.
class RunSinks : public SampleSink {
 public:
  RunSinks(RunWriter* writer, MetricsAccumulator* metrics, Reporter* reporter,
           Reporter::RunView view, const std::atomic<bool>* cancel, std::atomic<bool>* stop);
  void OnSample(const Sample& s) override;
  /// Samples reported to the Reporter so far.
  long reported() const { return reported_; }

 private:
  RunWriter* writer_;
  MetricsAccumulator* metrics_;
  Reporter* reporter_;
  Reporter::RunView view_;
  const std::atomic<bool>* cancel_;
  std::atomic<bool>* stop_;
  long reported_ = 0;
};

/// Runs the selected runs on a pool of threads. A thread takes the next run
/// in spec order and starts its group under a mutex, so that groups are
/// created in spec order whatever the completion order. A numerical failure
/// ends that run only (its trace is kept up to the failure, status
/// "failed"); a signal (`cancel`) or an exception stops every run at its
/// next sample.
class Scheduler {
 public:
  enum class End { kNotStarted, kCompleted, kStopped };

  /// `file`: the trace of every run; or, when `point_paths` is given (one
  /// per run: --resume), each run goes to its own file there (root
  /// attributes spec_hash, `version`, `spec_name`), committed when the run
  /// completes and removed otherwise. The pointers must outlive the
  /// scheduler.
  Scheduler(const std::vector<const RunSpec*>& runs, TraceFile* file, Reporter* reporter,
            const std::atomic<bool>* cancel, const std::vector<std::string>* point_paths = nullptr,
            const std::string* spec_hash = nullptr, const std::string* version = nullptr,
            const std::string* spec_name = nullptr);

  /// Runs everything on `jobs` threads (the calling one when jobs is 1),
  /// clears the progress line, then rethrows the first exception of any run.
  void Run(int jobs);

  /// One slot per run, in the order of `runs`.
  const std::vector<RunOutcome>& outcomes() const { return outcomes_; }
  const std::vector<End>& ends() const { return ends_; }
  /// Every run ran to its end (ok or failed), none was stopped or left.
  bool AllCompleted() const;

 private:
  void Work();
  void RunOne(std::size_t i, RunWriter* writer);

  const std::vector<const RunSpec*>& runs_;
  TraceFile* file_;
  Reporter* reporter_;
  const std::atomic<bool>* cancel_;
  const std::vector<std::string>* point_paths_;
  const std::string *spec_hash_, *version_, *spec_name_;
  std::atomic<bool> stop_{false};  // the runs in flight stop at their next sample
  std::mutex dispatch_mutex_;      // guards next_, error_ and the group creation
  std::size_t next_ = 0;
  std::exception_ptr error_;
  std::vector<RunOutcome> outcomes_;  // one slot per run, written by the thread running it
  std::vector<End> ends_;
};

}  // namespace stewart::runner
