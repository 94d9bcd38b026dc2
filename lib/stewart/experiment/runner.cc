#include "stewart/experiment/runner.h"

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "stewart/experiment/runner_summary.h"
#include "stewart/io/hdf5_writer.h"

namespace stewart {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string Fixed(double v, int digits) {
  if (std::isnan(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// "42.0 s", "3m07s", "2h05m".
std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  char buf[64];
  const long s = std::lround(seconds);
  if (seconds < 60) {
    std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  }
  return buf;
}

// Parses a non-empty string of decimal digits; false if it is not one (or
// too large for an int).
bool ParseCount(const std::string& text, int* value) {
  if (text.empty() || text.size() > 9) return false;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
  }
  *value = std::stoi(text);
  return true;
}

// The progress line and the summary lines of the runs in flight. Every
// write to the stream is serialised; the line is redrawn at most five times a
// second, by whichever run reports when it is due.
class Reporter {
 public:
  // `aggregate`: more than one run in flight, so the line counts points.
  Reporter(std::ostream* out, bool progress, bool aggregate, std::size_t points,
           long total_samples)
      : out_(out), draw_(progress && out != nullptr), aggregate_(aggregate), points_(points),
        total_samples_(total_samples), start_(Clock::now()), last_(start_) {}

  // What a run tells about itself when it reports.
  struct RunView {
    const std::string* name;
    double duration;
    Clock::time_point start;
  };

  // `delta` more samples of the run `run`, now at sample `s`.
  void Tick(const RunView& run, const Sample& s, long delta) {
    samples_done_.fetch_add(delta, std::memory_order_relaxed);
    if (!draw_) return;
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;  // another run is drawing
    const Clock::time_point now = Clock::now();
    if (Seconds(last_, now) < 0.2) return;
    last_ = now;
    char line[256];
    if (aggregate_) {
      const double elapsed = Seconds(start_, now);
      const double fraction = static_cast<double>(samples_done_.load(std::memory_order_relaxed)) /
                              static_cast<double>(std::max(1L, total_samples_));
      const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : NAN;
      std::snprintf(line, sizeof line, "\rpoints %zu / %zu done, %zu running, %s elapsed, ETA %s   ",
                    points_done_, points_, in_flight_, FormatDuration(elapsed).c_str(),
                    FormatDuration(eta).c_str());
    } else {
      const double elapsed = Seconds(run.start, now);
      std::snprintf(line, sizeof line, "\r%s: t = %.2f / %.2f s, %.0f samples/s   ",
                    run.name->c_str(), s.t, run.duration,
                    elapsed > 0 ? (s.index + 1) / elapsed : 0.0);
    }
    *out_ << line << std::flush;
    drawn_ = true;
  }

  void Started() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++in_flight_;
  }

  // The run ended; `remaining` samples it never reported are counted done.
  // Prints its summary line if `print`.
  void Ended(const RunOutcome& run, long remaining, bool print) {
    samples_done_.fetch_add(remaining, std::memory_order_relaxed);
    std::lock_guard<std::mutex> lock(mutex_);
    --in_flight_;
    ++points_done_;
    if (print && out_ != nullptr) {
      ClearLocked();
      *out_ << FormatSummaryLine(run) << "\n" << std::flush;
    }
  }

  void Clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    ClearLocked();
  }

 private:
  void ClearLocked() {
    if (drawn_) *out_ << "\r\033[K" << std::flush;
    drawn_ = false;
  }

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

// Forwards a run's samples to its trace and metrics, reports progress every
// 64 samples, and turns an external cancel into the experiment's stop flag.
class RunSinks : public SampleSink {
 public:
  RunSinks(RunWriter* writer, MetricsAccumulator* metrics, Reporter* reporter,
           Reporter::RunView view, const std::atomic<bool>* cancel, std::atomic<bool>* stop)
      : writer_(writer), metrics_(metrics), reporter_(reporter), view_(view), cancel_(cancel),
        stop_(stop) {}

  void OnSample(const Sample& s) override {
    writer_->OnSample(s);
    metrics_->OnSample(s);
    if (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) {
      stop_->store(true, std::memory_order_relaxed);
    }
    if ((s.index & 63) == 63) {
      reporter_->Tick(view_, s, s.index + 1 - reported_);
      reported_ = s.index + 1;
    }
  }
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

// Runs the selected runs on a pool of threads. A thread takes the next run in
// spec order and starts its group under dispatch_mutex_, so that groups are
// created in spec order whatever the completion order.
class Scheduler {
 public:
  enum class End { kNotStarted, kCompleted, kStopped };

  // `file`: the trace of every run; or, when `point_paths` is given (one per
  // run: --resume), each run goes to its own file there, committed when the
  // run completes and removed otherwise.
  Scheduler(const std::vector<const RunSpec*>& runs, TraceFile* file, Reporter* reporter,
            bool stop_on_failure, const std::atomic<bool>* cancel,
            const std::vector<std::string>* point_paths = nullptr,
            const std::string* spec_hash = nullptr, const std::string* version = nullptr,
            const std::string* spec_name = nullptr)
      : runs_(runs), file_(file), reporter_(reporter), stop_on_failure_(stop_on_failure),
        cancel_(cancel), point_paths_(point_paths), spec_hash_(spec_hash), version_(version),
        spec_name_(spec_name), outcomes_(runs.size()), ends_(runs.size(), End::kNotStarted) {}

  // Runs everything on `jobs` threads (the calling one when jobs is 1), then
  // rethrows the first exception of any run.
  void Run(int jobs) {
    if (jobs <= 1) {
      Work();
    } else {
      std::vector<std::thread> threads;
      for (int i = 0; i < jobs; ++i) threads.emplace_back([this] { Work(); });
      for (std::thread& t : threads) t.join();
    }
    if (error_) std::rethrow_exception(error_);
  }

  const std::vector<RunOutcome>& outcomes() const { return outcomes_; }
  const std::vector<End>& ends() const { return ends_; }

 private:
  void Work() {
    try {
      while (true) {
        std::size_t i = 0;
        std::unique_ptr<TraceFile> point_file;
        std::unique_ptr<RunWriter> writer;
        {
          std::lock_guard<std::mutex> lock(dispatch_mutex_);
          if (stop_.load() || next_ == runs_.size()) return;
          i = next_++;
          const RunSpec& run = *runs_[i];
          TraceFile* file = file_;
          if (point_paths_ != nullptr) {
            point_file = std::make_unique<TraceFile>((*point_paths_)[i], true, *spec_name_, *version_);
            point_file->WriteStringAttribute("/", root_attribute::kSpecHash, *spec_hash_);
            file = point_file.get();
          }
          writer = file->BeginRun(run.name, run.resolved_yaml, run.config.seed, run.output_every);
        }
        RunOne(i, writer.get());
        if (point_file && ends_[i] == End::kCompleted) {
          writer.reset();
          point_file->Commit();
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(dispatch_mutex_);
      if (!error_) error_ = std::current_exception();
      stop_.store(true);
    }
  }

  void RunOne(std::size_t i, RunWriter* writer) {
    const RunSpec& run = *runs_[i];
    RunOutcome& ro = outcomes_[i];
    ro.name = run.name;
    for (const auto& [key, value] : run.swept_values) {
      ro.label += (ro.label.empty() ? "" : " ") + key + "=" + value;
    }
    reporter_->Started();
    const Clock::time_point start = Clock::now();
    const PlatformModel model(run.config.platform);
    MetricsAccumulator metrics(model.home(), run.config.steady_from);
    RunSinks sinks(writer, &metrics, reporter_, {&run.name, run.config.duration, start}, cancel_,
                   &stop_);
    const ClosedLoopResult result = RunClosedLoop(run.config, &sinks, &stop_);
    ro.status = result.status;
    ro.metrics = metrics.Result();
    ro.counters = result.counters;
    ro.samples = result.samples;
    writer->Finish(ro.metrics, ro.counters, ro.status);
    ro.wall_seconds = Seconds(start, Clock::now());
    // "interrupted" is the closed loop's answer to the stop flag: a signal,
    // another run's failure or an exception.
    const bool stopped = ro.status.reason == StopReason::kInterrupted;
    ends_[i] = stopped ? End::kStopped : End::kCompleted;
    if (!stopped && !ro.status.ok() && stop_on_failure_) stop_.store(true);
    const bool signalled = cancel_ != nullptr && cancel_->load();
    reporter_->Ended(ro, CountSamples(run.config) - sinks.reported(), !stopped || signalled);
  }

  const std::vector<const RunSpec*>& runs_;
  TraceFile* file_;
  Reporter* reporter_;
  const bool stop_on_failure_;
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

}  // namespace

Shard ParseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  Shard shard;
  if (slash == std::string::npos || !ParseCount(text.substr(0, slash), &shard.index) ||
      !ParseCount(text.substr(slash + 1), &shard.count) || shard.count < 1 ||
      shard.index >= shard.count) {
    throw std::invalid_argument("--shard: expected I/N with 0 <= I < N (e.g. 0/4), got '" + text +
                                "'");
  }
  return shard;
}

bool InShard(const ExperimentSpec& /*spec*/, std::size_t position, const Shard& shard) {
  return static_cast<long>(position % static_cast<std::size_t>(shard.count)) == shard.index;
}

std::string ExperimentHash(const ExperimentSpec& spec) {
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a, 64 bits
  auto add = [&](const std::string& text) {
    // Length first, so that field boundaries count.
    std::uint64_t size = text.size();
    for (int i = 0; i < 8; ++i, size >>= 8) {
      hash = (hash ^ (size & 0xff)) * 1099511628211ull;
    }
    for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  };
  add(spec.name);
  for (const RunSpec& run : spec.runs) {
    add(run.name);
    add(run.resolved_yaml);
    if (!run.input_digest.empty()) add(run.input_digest);  // the CSV files' contents
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(hash));
  return buf;
}

std::string FormatSummaryLine(const RunOutcome& run) {
  const Metrics& m = run.metrics;
  std::string line = run.name + (run.label.empty() ? "" : " (" + run.label + ")") + ": " + (run.status.ok() ? "ok" : "FAILED") +
                     "  peak_z " + Fixed(m.peak_z, 4) + " m  peak_theta_y " +
                     Fixed(m.peak_theta_y, 4) + " rad  force_settle " +
                     Fixed(m.force_settle_time, 3) + " s  steady_angle " +
                     Fixed(m.steady_angle_error, 5) + " rad  nees " + Fixed(m.mean_nees, 2) + "  (" +
                     std::to_string(run.samples) + " samples, " + Fixed(run.wall_seconds, 2) + " s)";
  if (!run.status.ok()) {
    line += "  ";
    line += StopReasonName(run.status.reason);
    line += " at t = " + Fixed(run.status.time, 4) + " s: " + run.status.message;
  }
  return line;
}

namespace {

// The outcome of a point kept in its resume file, read back.
RunOutcome ReadKeptPoint(const std::string& path, const RunSpec& run, const std::string& hash) {
  const TraceReader reader(path);
  if (reader.ReadStringAttribute("/", root_attribute::kSpecHash) != hash || !reader.Exists(run.name)) {
    throw OutputError("cannot resume: " + path + " holds a point of another experiment (the spec "
                      "or a --set changed); remove its folder to start afresh");
  }
  RunOutcome o;
  o.name = run.name;
  for (const auto& [key, value] : run.swept_values) o.label += (o.label.empty() ? "" : " ") + key + "=" + value;
  o.resumed = true;
  // A kept point is a finished one: "ok" with no reason, or "failed" with one.
  const bool ok = reader.ReadStringAttribute(run.name, "status") == "ok";
  const std::string quantity = reader.ReadStringAttribute(run.name, "status_quantity");
  const std::optional<StopReason> reason = ParseStopReason(quantity);
  if (!reason || ok != (*reason == StopReason::kNone)) {
    throw OutputError("cannot resume: " + path + " holds point '" + run.name +
                      "' with an unknown status_quantity '" + quantity +
                      "'; remove its folder to start afresh");
  }
  o.status.reason = *reason;
  o.status.message = reader.ReadStringAttribute(run.name, "message");
  o.status.time = reader.ReadNumberAttribute(run.name, "status_time");
  for (const auto& [name, value] : Metrics{}.Named()) {
    o.stored_metrics.emplace_back(name, reader.ReadScalar(run.name + "/metrics/" + name));
  }
  for (const auto& [name, value] : IntegratorCounters{}.Named()) {
    o.stored_counters.emplace_back(name, static_cast<long>(reader.ReadInteger(run.name + "/metrics/" + name)));
  }
  o.samples = static_cast<long>(reader.ReadShape(run.name + "/t").at(0));
  return o;
}

// RunExperiment with options.resume_dir: every point into its own file of
// the folder, the output assembled from them at the end.
ExperimentOutcome RunResumable(const ExperimentSpec& spec, const RunnerOptions& options,
                               const std::vector<std::size_t>& positions, int jobs,
                               const std::atomic<bool>* cancel) {
  const std::string& dir = options.resume_dir;
  TraceFile::CheckWritable(options.output_path, options.overwrite);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir)) {
    throw OutputError("cannot create the resume folder '" + dir + "'");
  }
  const std::string hash = ExperimentHash(spec);
  std::vector<RunOutcome> outcomes(positions.size());
  std::vector<std::string> paths;
  std::vector<const RunSpec*> todo;
  std::vector<std::string> todo_paths;
  std::vector<std::size_t> todo_index;
  long total_samples = 0;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const RunSpec& run = spec.runs[positions[k]];
    paths.push_back(dir + "/" + std::to_string(positions[k]) + ".h5");
    if (std::filesystem::exists(paths.back(), ec)) {
      outcomes[k] = ReadKeptPoint(paths.back(), run, hash);
      if (options.out != nullptr) *options.out << run.name << ": kept from the interrupted run\n";
      continue;
    }
    todo.push_back(&run);
    todo_paths.push_back(paths.back());
    todo_index.push_back(k);
    total_samples += CountSamples(run.config);
  }
  const int used = std::max(1, std::min(jobs, static_cast<int>(todo.size())));
  Reporter reporter(options.out, options.progress, used > 1, todo.size(), total_samples);
  Scheduler scheduler(todo, nullptr, &reporter, /*stop_on_failure=*/false, cancel, &todo_paths,
                      &hash, &options.version, &spec.name);
  try {
    scheduler.Run(used);
  } catch (...) {
    reporter.Clear();
    throw;
  }
  reporter.Clear();
  ExperimentOutcome outcome;
  const bool signalled = cancel != nullptr && cancel->load();
  bool all_completed = true;
  for (std::size_t j = 0; j < todo.size(); ++j) {
    const Scheduler::End end = scheduler.ends()[j];
    all_completed = all_completed && end == Scheduler::End::kCompleted;
    outcomes[todo_index[j]] = scheduler.outcomes()[j];
  }
  for (std::size_t k = 0; k < positions.size(); ++k) {
    if (!outcomes[k].name.empty()) outcome.runs.push_back(outcomes[k]);
  }
  outcome.interrupted = signalled && !all_completed;
  if (!all_completed) return outcome;  // the finished points stay in the folder
  std::vector<const RunSpec*> runs;
  for (std::size_t p : positions) runs.push_back(&spec.runs[p]);
  TraceFile file(options.output_path, options.overwrite, spec.name, options.version);
  runner_detail::WriteRootAttributes(spec, options.shard, &file);
  for (std::size_t k = 0; k < positions.size(); ++k) {
    if (cancel != nullptr && cancel->load()) {
      outcome.interrupted = true;
      return outcome;  // the points stay; the file's destructor removes the temporary
    }
    file.CopyFrom(paths[k], runs[k]->name, runs[k]->name);
  }
  if (spec.is_sweep) file.WriteSummary(runner_detail::SweepSummary(spec, runs, outcomes));
  file.Commit();
  outcome.committed = true;
  for (const std::string& path : paths) std::filesystem::remove(path, ec);
  std::filesystem::remove(dir, ec);  // only when empty
  return outcome;
}

}  // namespace

std::string ResumeFolder(const std::string& output_path) {
  const std::size_t slash = output_path.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "" : output_path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? output_path : output_path.substr(slash + 1);
  return folder + "." + base + ".resume";
}

ExperimentOutcome RunExperiment(const ExperimentSpec& spec, const RunnerOptions& options,
                                const std::atomic<bool>* cancel) {
  const Shard shard = options.shard.value_or(Shard{});
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    throw std::invalid_argument("shard " + std::to_string(shard.index) + "/" +
                                std::to_string(shard.count) + ": expected I/N with 0 <= I < N");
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
    return RunResumable(spec, options, positions, options.jobs > 0 ? options.jobs : cores, cancel);
  }
  const int jobs = std::max(1, std::min(options.jobs > 0 ? options.jobs : cores,
                                        static_cast<int>(runs.size())));

  TraceFile::CheckWritable(options.output_path, options.overwrite);
  TraceFile file(options.output_path, options.overwrite, spec.name, options.version);
  runner_detail::WriteRootAttributes(spec, options.shard, &file);
  Reporter reporter(options.out, options.progress, jobs > 1, runs.size(), total_samples);
  // A numerical failure ends that run only: its trace is kept up to the failure
  // (status "failed"), the other runs carry on, and the file is committed.
  Scheduler scheduler(runs, &file, &reporter, /*stop_on_failure=*/false, cancel);
  try {
    scheduler.Run(jobs);
  } catch (...) {
    reporter.Clear();
    throw;  // the file's destructor removes the temporary
  }
  reporter.Clear();

  ExperimentOutcome outcome;
  const bool signalled = cancel != nullptr && cancel->load();
  bool all_completed = true, all_ok = true;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Scheduler::End end = scheduler.ends()[i];
    all_completed = all_completed && end == Scheduler::End::kCompleted;
    if (end == Scheduler::End::kCompleted || (end == Scheduler::End::kStopped && signalled)) {
      outcome.runs.push_back(scheduler.outcomes()[i]);
      all_ok = all_ok && outcome.runs.back().status.ok();
    }
  }
  outcome.interrupted = signalled && !all_completed;
  if (all_completed) {
    if (spec.is_sweep) file.WriteSummary(runner_detail::SweepSummary(spec, runs, scheduler.outcomes()));
    file.Commit();
    outcome.committed = true;
  } else {
    file.Abort();
  }
  return outcome;
}

}  // namespace stewart
