// Cost of the closed loop per 1 ms sample and of a whole scenario: one EKF
// step (Predict + Update), one controller step, one closed-loop sample
// (ClosedLoop::Step: advance the plant, measure, predict, update, control),
// each of its four parts timed alone, and the paper's
// 8 s step scenario end to end: without a sink, with the streaming metrics,
// and with metrics and the full HDF5 trace (every sample kept, as the CLI
// writes it). The scenario benchmarks report the real-time factor,
// simulated seconds per CPU second.
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "stewart/estimation/estimator.h"
#include "stewart/io/hdf5_writer.h"
#include "stewart/sim/closed_loop.h"
#include "stewart/sim/metrics.h"

namespace stewart {
namespace {

// A representative operating point for the per-step benchmarks: the step
// scenario 50 ms after the force came on (platform moving, force estimate
// converging, every coupling of the model non-zero).
constexpr long kRepresentativeSample = 2050;

// The paper's step scenario with feedforward, stepped up to and including
// kRepresentativeSample; null if it stopped before.
std::unique_ptr<ClosedLoop> LoopAtRepresentativeSample() {
  auto loop = std::make_unique<ClosedLoop>(PaperScenario("step-with-feedforward"));
  while (loop->samples() <= kRepresentativeSample) {
    if (!loop->Step().ok()) return nullptr;
  }
  return loop;
}

// Predict + Update from the same prior every iteration: the filter copy keeps
// the state from drifting (ekf_bench's BM_EkfCopy measures that copy, ~1% here).
void BM_EkfStep(benchmark::State& st) {
  const std::unique_ptr<ClosedLoop> loop = LoopAtRepresentativeSample();
  if (!loop) return st.SkipWithError("the scenario failed before the sample");
  const PlatformEkf& filter = dynamic_cast<const EkfEstimator&>(loop->estimator()).filter();
  const Sample& s = loop->sample();
  for (auto _ : st) {
    PlatformEkf ekf = filter;
    ekf.Predict(s.u, 1e-3);
    auto result = ekf.Update(s.y);
    benchmark::DoNotOptimize(result);
    benchmark::DoNotOptimize(ekf.state().data());
  }
}
BENCHMARK(BM_EkfStep)->Unit(benchmark::kMicrosecond);

// u = u₀ + K(x̂₁₂ − χ_ref) + u_ff with and without the feedforward solve.
void BM_ControllerStep(benchmark::State& st) {
  const std::unique_ptr<ClosedLoop> loop = LoopAtRepresentativeSample();
  if (!loop) return st.SkipWithError("the scenario failed before the sample");
  const ScenarioConfig config = PaperScenario("step-with-feedforward");
  ControllerOptions options = config.controller;
  options.feedforward = st.range(0) != 0;
  const LinearController controller(PlatformModel(config.platform), options);
  const Vector18d& x_hat = loop->sample().x_hat;
  Vector6d u_ff;
  for (auto _ : st) {
    benchmark::DoNotOptimize(x_hat.data());
    Vector6d u = controller.Compute(x_hat, &u_ff);
    benchmark::DoNotOptimize(u.data());
  }
}
BENCHMARK(BM_ControllerStep)->ArgName("feedforward")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// One sample of the running step scenario (ClosedLoop::Step: plant, sensors,
// filter, controller and the monitors; no sink). At the end of the scenario
// it restarts, untimed, from t = 0.
void BM_ClosedLoopSample(benchmark::State& st) {
  const ScenarioConfig config = PaperScenario("step-with-feedforward");
  auto loop = std::make_unique<ClosedLoop>(config);
  for (auto _ : st) {
    if (loop->done()) {
      st.PauseTiming();
      loop = std::make_unique<ClosedLoop>(config);
      st.ResumeTiming();
    }
    if (!loop->Step().ok()) return st.SkipWithError("the scenario failed");
  }
}
BENCHMARK(BM_ClosedLoopSample)->Unit(benchmark::kMicrosecond);

// One part of that sample (ClosedLoop's AdvancePlant, Sense, Estimate,
// Control), timed alone while the loop runs whole samples: the cost of each
// component per sample (the four add up to about BM_ClosedLoopSample).
enum class Part { kPlant, kSense, kEstimate, kControl };

void BM_ClosedLoopPart(benchmark::State& st, Part part) {
  using Clock = std::chrono::steady_clock;
  const ScenarioConfig config = PaperScenario("step-with-feedforward");
  auto loop = std::make_unique<ClosedLoop>(config);
  const std::array<const Status& (ClosedLoop::*)(), 4> parts = {
      &ClosedLoop::AdvancePlant, &ClosedLoop::Sense, &ClosedLoop::Estimate, &ClosedLoop::Control};
  for (auto _ : st) {
    if (loop->done()) loop = std::make_unique<ClosedLoop>(config);
    double seconds = 0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const Clock::time_point start = Clock::now();
      const Status& status = ((*loop).*parts[i])();
      if (i == static_cast<std::size_t>(part)) {
        seconds = std::chrono::duration<double>(Clock::now() - start).count();
      }
      if (!status.ok()) return st.SkipWithError("the scenario failed");
    }
    st.SetIterationTime(seconds);
  }
}
BENCHMARK_CAPTURE(BM_ClosedLoopPart, Plant, Part::kPlant)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ClosedLoopPart, Sense, Part::kSense)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ClosedLoopPart, Estimate, Part::kEstimate)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ClosedLoopPart, Control, Part::kControl)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

// Both sinks of a CLI run: the trace writer and the metrics.
class TraceAndMetrics : public SampleSink {
 public:
  TraceAndMetrics(RunWriter* writer, MetricsAccumulator* metrics)
      : writer_(writer), metrics_(metrics) {}
  void OnSample(const Sample& s) override {
    writer_->OnSample(s);
    metrics_->OnSample(s);
  }

 private:
  RunWriter* writer_;
  MetricsAccumulator* metrics_;
};

enum class Sink { kNone, kMetrics, kTrace };

// A whole paper scenario through RunClosedLoop: without a sink (plant, filter
// and controller alone), with the streaming metrics (what ComputeMetrics
// does), or with the metrics and the trace written into an HDF5 file in the
// working folder and committed (fsync included: its wait is not CPU time).
// real_time_factor = simulated s / CPU s.
void BM_Scenario(benchmark::State& st, const std::string& name, Sink sink) {
  const ScenarioConfig config = PaperScenario(name);
  const PlatformModel model(config.platform);
  const std::string path = "closed_loop_bench." + std::to_string(::getpid()) + ".h5";
  long samples = 0;
  for (auto _ : st) {
    MetricsAccumulator metrics(model.home(), config.steady_from);
    ClosedLoopResult result;
    if (sink == Sink::kTrace) {
      TraceFile file(path, /*overwrite=*/true, name, "bench");
      std::unique_ptr<RunWriter> writer = file.BeginRun(name, "", config.seed, 1);
      TraceAndMetrics both(writer.get(), &metrics);
      result = RunClosedLoop(config, &both);
      writer->Finish(metrics.Result(), result.counters, result.status);
      file.Commit();
    } else {
      result = RunClosedLoop(config, sink == Sink::kMetrics ? &metrics : nullptr);
    }
    if (!result.status.ok()) return st.SkipWithError(result.status.message.c_str());
    samples = result.samples;
    benchmark::DoNotOptimize(metrics.Result());
  }
  std::remove(path.c_str());
  // Rates divide by the CPU time: real_time_factor = simulated s per CPU s,
  // cpu_per_sample = CPU s per sample.
  st.counters["real_time_factor"] =
      benchmark::Counter(config.duration, benchmark::Counter::kIsIterationInvariantRate);
  st.counters["cpu_per_sample"] = benchmark::Counter(
      static_cast<double>(samples),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_Scenario, StepNoSink, "step-with-feedforward", Sink::kNone)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Scenario, StepMetrics, "step-with-feedforward", Sink::kMetrics)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Scenario, StepMetricsTrace, "step-with-feedforward", Sink::kTrace)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stewart

BENCHMARK_MAIN();
