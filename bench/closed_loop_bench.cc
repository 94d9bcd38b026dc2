// Cost of the closed loop per 1 ms sample and of a whole scenario: one EKF
// step (Predict + Update), one controller step, one closed-loop sample
// (measure, predict, update, control, advance the plant), and the paper's
// 8 s step scenario end to end: without a sink, with the streaming metrics,
// and with metrics and the full HDF5 trace (every sample kept, as the CLI
// writes it). The scenario benchmarks report the real-time factor,
// simulated seconds per CPU second.
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "stewart/sim/metrics.h"
#include "stewart/io/hdf5_writer.h"
#include "stewart/model/dynamics.h"
#include "stewart/sim/closed_loop.h"
#include "stewart/sim/sensors.h"

namespace stewart {
namespace {

// Everything one closed-loop sample touches, built as RunClosedLoop builds it
// for the paper's step scenario with feedforward, and stepped the same way
// (see closed_loop.h for the sample order).
class Loop {
 public:
  explicit Loop(const ScenarioConfig& config)
      : config_(config),
        model_(config.platform),
        load_(config.force.MakeLoad(config.sample_period)),
        plant_(model_, config.plant, HomeAtRest(model_), 0.0),
        sensors_(model_, config.sensors, config.seed),
        controller_(model_, config.controller) {
    y_ = sensors_.Measure(plant_.state(), load_.point(0.0));
    ekf_ = std::make_unique<PlatformEkf>(
        MakePlatformEkf(model_, config.estimator, config.sensors, y_));
    Control();
  }

  // Sample k + 1 after sample k: advance the plant under u_k, then measure,
  // predict, update and compute u_{k+1}. False on a numerical failure.
  bool Step() {
    const double dt = config_.sample_period;
    const double t1 = static_cast<double>(k_ + 1) * dt;
    if (!plant_.Advance(t1, u_, load_).ok()) return false;
    ++k_;
    y_ = sensors_.Measure(plant_.state(), load_.point(t1));
    if (!ekf_->Predict(u_, dt)) return false;
    if (!ekf_->Update(y_).status.ok()) return false;
    Control();
    return true;
  }

  long k() const { return k_; }
  const PlatformEkf& ekf() const { return *ekf_; }
  const Vector6d& u() const { return u_; }
  const Vector9d& y() const { return y_; }

 private:
  static Vector12d HomeAtRest(const PlatformModel& model) {
    Vector12d chi = Vector12d::Zero();
    chi.head<6>() = model.home();
    return chi;
  }
  void Control() { u_ = controller_.Compute(ekf_->state(), &u_ff_); }

  ScenarioConfig config_;
  PlatformModel model_;
  ExternalLoad load_;
  CvodePlant plant_;
  SensorSimulator sensors_;
  LinearController controller_;
  std::unique_ptr<PlatformEkf> ekf_;  // built from the first measurement
  long k_ = 0;
  Vector9d y_;
  Vector6d u_, u_ff_;
};

// A representative operating point for the per-step benchmarks: the step
// scenario 50 ms after the force came on (platform moving, force estimate
// converging, every coupling of the model non-zero).
constexpr long kRepresentativeSample = 2050;

std::unique_ptr<Loop> LoopAtRepresentativeSample() {
  auto loop = std::make_unique<Loop>(PaperScenario("step-with-feedforward"));
  while (loop->k() < kRepresentativeSample) {
    if (!loop->Step()) return nullptr;
  }
  return loop;
}

// Predict + Update from the same prior every iteration: the filter copy keeps
// the state from drifting (ekf_bench's BM_EkfCopy measures that copy, ~1% here).
void BM_EkfStep(benchmark::State& st) {
  const std::unique_ptr<Loop> loop = LoopAtRepresentativeSample();
  if (!loop) return st.SkipWithError("the scenario failed before the sample");
  for (auto _ : st) {
    PlatformEkf ekf = loop->ekf();
    ekf.Predict(loop->u(), 1e-3);
    auto result = ekf.Update(loop->y());
    benchmark::DoNotOptimize(result);
    benchmark::DoNotOptimize(ekf.state().data());
  }
}
BENCHMARK(BM_EkfStep)->Unit(benchmark::kMicrosecond);

// u = u₀ + K(x̂₁₂ − χ_ref) + u_ff with and without the feedforward solve.
void BM_ControllerStep(benchmark::State& st) {
  const std::unique_ptr<Loop> loop = LoopAtRepresentativeSample();
  if (!loop) return st.SkipWithError("the scenario failed before the sample");
  const ScenarioConfig config = PaperScenario("step-with-feedforward");
  ControllerOptions options = config.controller;
  options.feedforward = st.range(0) != 0;
  const LinearController controller(PlatformModel(config.platform), options);
  Vector6d u_ff;
  for (auto _ : st) {
    benchmark::DoNotOptimize(loop->ekf().state().data());
    Vector6d u = controller.Compute(loop->ekf().state(), &u_ff);
    benchmark::DoNotOptimize(u.data());
  }
}
BENCHMARK(BM_ControllerStep)->ArgName("feedforward")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// One sample of the running step scenario (plant + filter + controller, no
// sink). At the end of the scenario it restarts, untimed, from t = 0.
void BM_ClosedLoopSample(benchmark::State& st) {
  const ScenarioConfig config = PaperScenario("step-with-feedforward");
  const long last = CountSamples(config) - 1;
  auto loop = std::make_unique<Loop>(config);
  for (auto _ : st) {
    if (loop->k() == last) {
      st.PauseTiming();
      loop = std::make_unique<Loop>(config);
      st.ResumeTiming();
    }
    if (!loop->Step()) return st.SkipWithError("the scenario failed");
  }
}
BENCHMARK(BM_ClosedLoopSample)->Unit(benchmark::kMicrosecond);

// A whole paper scenario through RunClosedLoop: without a sink (plant, filter
// and controller alone), or with the streaming metrics (what ComputeMetrics
// does; no trace file). real_time_factor = simulated s / CPU s.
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
  st.counters["cpu_per_sample"] =
      benchmark::Counter(static_cast<double>(samples),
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
