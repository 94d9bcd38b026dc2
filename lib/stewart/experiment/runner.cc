#include "stewart/experiment/runner.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "stewart/io/hdf5_writer.h"

namespace stewart {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Forwards samples to the trace and the metrics, and draws the progress line
// at most five times a second.
class RunSinks : public SampleSink {
 public:
  RunSinks(RunWriter* writer, MetricsAccumulator* metrics, const std::string& name, double duration,
           std::ostream* progress)
      : writer_(writer), metrics_(metrics), name_(name), duration_(duration), progress_(progress),
        start_(Clock::now()), last_(start_) {}

  void OnSample(const Sample& s) override {
    writer_->OnSample(s);
    metrics_->OnSample(s);
    if (progress_ != nullptr && (s.index & 63) == 0) {
      const Clock::time_point now = Clock::now();
      if (Seconds(last_, now) >= 0.2) {
        last_ = now;
        const double elapsed = Seconds(start_, now);
        char line[256];
        std::snprintf(line, sizeof line, "\r%s: t = %.2f / %.2f s, %.0f samples/s   ",
                      name_.c_str(), s.t, duration_, elapsed > 0 ? (s.index + 1) / elapsed : 0.0);
        *progress_ << line << std::flush;
        drawn_ = true;
      }
    }
  }
  void ClearLine() {
    if (drawn_) *progress_ << "\r\033[K" << std::flush;
  }

 private:
  RunWriter* writer_;
  MetricsAccumulator* metrics_;
  std::string name_;
  double duration_;
  std::ostream* progress_;
  Clock::time_point start_, last_;
  bool drawn_ = false;
};

std::string Fixed(double v, int digits) {
  if (std::isnan(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

std::string FormatSummaryLine(const RunOutcome& run) {
  const Metrics& m = run.metrics;
  std::string line = run.name + ": " + (run.status.ok ? "ok" : "FAILED") +
                     "  peak_z " + Fixed(m.peak_z, 4) + " m  peak_theta_y " +
                     Fixed(m.peak_theta_y, 4) + " rad  force_settle " +
                     Fixed(m.force_settle_time, 3) + " s  steady_angle " +
                     Fixed(m.steady_angle_error, 5) + " rad  nees " + Fixed(m.mean_nees, 2) + "  (" +
                     std::to_string(run.samples) + " samples, " + Fixed(run.wall_seconds, 2) + " s)";
  if (!run.status.ok) line += "  " + run.status.quantity + " at t = " + Fixed(run.status.time, 4) +
                              " s: " + run.status.message;
  return line;
}

ExperimentOutcome RunExperiment(const ExperimentSpec& spec, const RunnerOptions& options,
                                const std::atomic<bool>* cancel) {
  TraceFile::CheckWritable(options.output_path, options.overwrite);
  TraceFile file(options.output_path, options.overwrite, spec.name, options.version);
  ExperimentOutcome outcome;
  bool all_ok = true;
  for (const RunSpec& run : spec.runs) {
    RunOutcome ro;
    ro.name = run.name;
    const Clock::time_point start = Clock::now();
    const PlatformModel model(run.config.platform);
    MetricsAccumulator metrics(model.home(), run.config.steady_from);
    std::unique_ptr<RunWriter> writer =
        file.BeginRun(run.name, run.resolved_yaml, run.config.seed, run.output_every);
    RunSinks sinks(writer.get(), &metrics, run.name, run.config.duration,
                   options.progress ? options.out : nullptr);
    const ClosedLoopResult result = RunClosedLoop(run.config, &sinks, cancel);
    sinks.ClearLine();
    ro.status = result.status;
    ro.metrics = metrics.Result();
    ro.counters = result.counters;
    ro.samples = result.samples;
    writer->Finish(ro.metrics, ro.counters, ro.status);
    ro.wall_seconds = Seconds(start, Clock::now());
    if (options.out != nullptr) *options.out << FormatSummaryLine(ro) << "\n" << std::flush;
    outcome.runs.push_back(ro);
    if (!result.status.ok) {
      all_ok = false;
      outcome.interrupted = result.status.quantity == "interrupted";
      break;
    }
  }
  if (all_ok) {
    file.Commit();
    outcome.committed = true;
  } else {
    file.Abort();
  }
  return outcome;
}

}  // namespace stewart
