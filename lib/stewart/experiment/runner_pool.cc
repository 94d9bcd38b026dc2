#include "stewart/experiment/runner_pool.h"

#include <algorithm>
#include <memory>
#include <thread>

namespace stewart::runner {

std::string PointLabel(const RunSpec& run) {
  std::string label;
  for (const auto& [key, value] : run.swept_values) {
    label += (label.empty() ? "" : " ") + key + "=" + value;
  }
  return label;
}

RunSinks::RunSinks(RunWriter* writer, MetricsAccumulator* metrics, Reporter* reporter,
                   Reporter::RunView view, const std::atomic<bool>* cancel, std::atomic<bool>* stop)
    : writer_(writer),
      metrics_(metrics),
      reporter_(reporter),
      view_(view),
      cancel_(cancel),
      stop_(stop) {}

void RunSinks::OnSample(const Sample& s) {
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

Scheduler::Scheduler(const std::vector<const RunSpec*>& runs, TraceFile* file, Reporter* reporter,
                     const std::atomic<bool>* cancel, const std::vector<std::string>* point_paths,
                     const std::string* spec_hash, const std::string* version,
                     const std::string* spec_name)
    : runs_(runs),
      file_(file),
      reporter_(reporter),
      cancel_(cancel),
      point_paths_(point_paths),
      spec_hash_(spec_hash),
      version_(version),
      spec_name_(spec_name),
      outcomes_(runs.size()),
      ends_(runs.size(), End::kNotStarted) {}

void Scheduler::Run(int jobs) {
  if (jobs <= 1) {
    Work();
  } else {
    std::vector<std::thread> threads;
    for (int i = 0; i < jobs; ++i) threads.emplace_back([this] { Work(); });
    for (std::thread& t : threads) t.join();
  }
  reporter_->Clear();
  if (error_) std::rethrow_exception(error_);
}

bool Scheduler::AllCompleted() const {
  return std::all_of(ends_.begin(), ends_.end(), [](End e) { return e == End::kCompleted; });
}

void Scheduler::Work() {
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
          point_file =
              std::make_unique<TraceFile>((*point_paths_)[i], true, *spec_name_, *version_);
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

void Scheduler::RunOne(std::size_t i, RunWriter* writer) {
  const RunSpec& run = *runs_[i];
  RunOutcome& ro = outcomes_[i];
  ro.name = run.name;
  ro.label = PointLabel(run);
  ro.tracking = run.config.reference.path != ReferenceOptions::Path::kHold;
  ro.multiple_hypothesis = run.config.estimator.kind == EstimatorOptions::Kind::kMhEkf;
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
  // An interruption is the closed loop's answer to the stop flag: a signal
  // or another run's exception.
  const bool stopped = ro.status.reason == StopReason::kInterrupted;
  ends_[i] = stopped ? End::kStopped : End::kCompleted;
  const bool signalled = cancel_ != nullptr && cancel_->load();
  reporter_->Ended(ro, CountSamples(run.config) - sinks.reported(), !stopped || signalled);
}

}  // namespace stewart::runner
