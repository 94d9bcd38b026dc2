// The runner's terminal output (experiment/runner.h): the progress line of
// the runs in flight and the summary line of each run as it ends.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <ostream>
#include <string>

#include "stewart/experiment/runner.h"
#include "stewart/sim/sample.h"

namespace stewart::runner {

using Clock = std::chrono::steady_clock;

/// Seconds from a to b.
double Seconds(Clock::time_point a, Clock::time_point b);

/// "42.0 s", "3m07s", "2h05m"; "?" when not finite.
std::string FormatDuration(double seconds);

/// The progress line and the summary lines of the runs in flight. Every
/// write to the stream is serialised; the line is redrawn at most five times
/// a second, by whichever run reports when it is due.
class Reporter {
 public:
  /// `out` may be null (silent); `progress`: draw the line (a terminal);
  /// `aggregate`: more than one run in flight, so the line counts points
  /// (of `points`, `total_samples` samples in all) instead of one run's time.
  Reporter(std::ostream* out, bool progress, bool aggregate, std::size_t points,
           long total_samples);

  /// What a run tells about itself when it reports.
  struct RunView {
    const std::string* name;
    double duration;
    Clock::time_point start;
  };

  /// `delta` more samples of the run `run`, now at sample `s`.
  void Tick(const RunView& run, const Sample& s, long delta);
  /// A run started.
  void Started();
  /// The run ended; `remaining` samples it never reported are counted done.
  /// Prints its summary line (FormatSummaryLine) if `print`.
  void Ended(const RunOutcome& run, long remaining, bool print);
  /// Clears the progress line.
  void Clear();

 private:
  void ClearLocked();

  std::ostream* out_;
  const bool draw_, aggregate_;
  const std::size_t points_;
  const long total_samples_;
  std::atomic<long> samples_done_{0};
  std::mutex mutex_;  // guards the members below and the stream
  std::size_t points_done_ = 0, in_flight_ = 0;
  Clock::time_point start_, last_;
  bool drawn_ = false;
};

}  // namespace stewart::runner
