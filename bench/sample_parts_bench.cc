// The cost per sample of each part of the closed loop, measured
// over the samples of a real run rather than at one operating point: the
// paper's 8 s step with feedforward (sim/scenario.h PaperScenario) is run
// once and recorded, and each part is then replayed over all its samples
// with the recorded inputs, as RunClosedLoop (sim/closed_loop.cc) calls it:
//   Plant      CvodePlant::Reset + Advance over [t_k, t_k+1) from χ_k under
//              u_k (bdf, adams);
//   Filter     the estimator from sample 0: Predict(u_k−1) (k > 0) and
//              Update(y_k) (ekf, mh-ekf);
//   Controller LinearController::Compute(x̂_k) with the feedforward;
//   Sensors    SensorSimulator::Measure(χ_k, r_k);
//   Metrics    MetricsAccumulator::OnSample;
//   Trace      a RunWriter keeping every sample (output.every 1; chunked,
//              shuffled, deflated), Finish and Commit, in the working folder;
//   ClosedLoop RunClosedLoop without a sink (all the parts but the last two,
//              plus the monitors), the sum the parts above should add up to.
// One iteration is the whole run; the counter us_per_sample is the CPU time
// per sample (µs), of the whole process (a compression thread would count).
// scripts/bench_speed.py prints them next to the floor (floor_bench) and the
// whole process.
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "stewart/control/controller.h"
#include "stewart/estimation/estimator.h"
#include "stewart/io/hdf5_writer.h"
#include "stewart/sim/closed_loop.h"
#include "stewart/sim/cvode_plant.h"
#include "stewart/sim/metrics.h"
#include "stewart/sim/scenario.h"
#include "stewart/sim/sensors.h"

namespace stewart {
namespace {

class Recorder : public SampleSink {
 public:
  void OnSample(const Sample& s) override { samples.push_back(s); }
  std::vector<Sample> samples;
};

// The recorded run, made once.
struct Run {
  ScenarioConfig config;
  std::vector<Sample> samples;

  static const Run& Get() {
    static const Run run = [] {
      Run r{PaperScenario("step-with-feedforward"), {}};
      Recorder recorder;
      const ClosedLoopResult result = RunClosedLoop(r.config, &recorder);
      if (!result.status.ok())
        std::fprintf(stderr, "run failed: %s\n", result.status.message.c_str());
      r.samples = std::move(recorder.samples);
      return r;
    }();
    return run;
  }
};

// Sets the counter us_per_sample = 1e6 · CPU s / (iterations · samples).
void PerSample(benchmark::State& st, size_t samples) {
  st.counters["us_per_sample"] = benchmark::Counter(
      static_cast<double>(samples) / 1e6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Plant(benchmark::State& st, PlantOptions::Method method) {
  const Run& run = Run::Get();
  const PlatformModel model(run.config.platform);
  const ExternalLoad load = run.config.force.MakeLoad(run.config.sample_period);
  PlantOptions options = run.config.plant;
  options.method = method;
  CvodePlant plant(model, options, run.samples[0].chi, 0.0);
  for (auto _ : st) {
    for (size_t k = 0; k + 1 < run.samples.size(); ++k) {
      plant.Reset(run.samples[k].chi, run.samples[k].t);
      benchmark::DoNotOptimize(plant.Advance(run.samples[k + 1].t, run.samples[k].u, load).ok());
    }
  }
  PerSample(st, run.samples.size() - 1);
  const IntegratorCounters c = plant.counters();
  st.counters["steps_per_sample"] = static_cast<double>(c.steps) / c.reinits;
  st.counters["f_per_sample"] = static_cast<double>(c.rhs_evals) / c.reinits;
}
BENCHMARK_CAPTURE(BM_Plant, bdf, PlantOptions::Method::kBdf)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plant, adams, PlantOptions::Method::kAdams)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

void BM_Filter(benchmark::State& st, EstimatorOptions::Kind kind) {
  const Run& run = Run::Get();
  const PlatformModel design(run.config.DesignPlatform());
  EstimatorOptions options = run.config.estimator;
  options.kind = kind;
  const double dt = run.config.sample_period;
  for (auto _ : st) {
    auto estimator = MakeEstimator(design, options, run.config.sensors, run.samples[0].y, dt);
    for (size_t k = 0; k < run.samples.size(); ++k) {
      if (k > 0) benchmark::DoNotOptimize(estimator->Predict(run.samples[k - 1].u, dt));
      benchmark::DoNotOptimize(estimator->Update(run.samples[k].y).nis);
    }
    benchmark::DoNotOptimize(estimator->estimate().data());
  }
  PerSample(st, run.samples.size());
}
BENCHMARK_CAPTURE(BM_Filter, ekf, EstimatorOptions::Kind::kEkf)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Filter, mh_ekf, EstimatorOptions::Kind::kMhEkf)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

void BM_Controller(benchmark::State& st) {
  const Run& run = Run::Get();
  const LinearController controller(PlatformModel(run.config.DesignPlatform()),
                                    run.config.controller);
  Vector6d u_ff;
  for (auto _ : st) {
    for (const Sample& s : run.samples) {
      Vector6d u = controller.Compute(s.x_hat, &u_ff);
      benchmark::DoNotOptimize(u.data());
    }
  }
  PerSample(st, run.samples.size());
}
BENCHMARK(BM_Controller)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

void BM_Sensors(benchmark::State& st) {
  const Run& run = Run::Get();
  const PlatformModel model(run.config.platform);
  for (auto _ : st) {
    SensorSimulator sensors(model, run.config.sensors, run.config.seed);
    for (const Sample& s : run.samples) {
      Vector9d y = sensors.Measure(s.chi, s.r);
      benchmark::DoNotOptimize(y.data());
    }
  }
  PerSample(st, run.samples.size());
}
BENCHMARK(BM_Sensors)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

void BM_Metrics(benchmark::State& st) {
  const Run& run = Run::Get();
  const PlatformModel model(run.config.platform);
  for (auto _ : st) {
    MetricsAccumulator metrics(model.home(), run.config.steady_from);
    for (const Sample& s : run.samples) metrics.OnSample(s);
    benchmark::DoNotOptimize(metrics.Result());
  }
  PerSample(st, run.samples.size());
}
BENCHMARK(BM_Metrics)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

// The trace of the CLI's run with output.every 1 (Finish writes the metrics
// group; Commit renames the file into place).
void BM_Trace(benchmark::State& st) {
  const Run& run = Run::Get();
  const std::string path = "sample_parts_bench." + std::to_string(::getpid()) + ".h5";
  const Metrics metrics;
  const IntegratorCounters counters;
  for (auto _ : st) {
    TraceFile file(path, /*overwrite=*/true, "step", "bench");
    std::unique_ptr<RunWriter> writer = file.BeginRun("with-feedforward", "", 1, 1);
    for (const Sample& s : run.samples) writer->OnSample(s);
    writer->Finish(metrics, counters, Status{});
    file.Commit();
  }
  std::remove(path.c_str());
  PerSample(st, run.samples.size());
}
BENCHMARK(BM_Trace)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

void BM_ClosedLoop(benchmark::State& st) {
  const Run& run = Run::Get();
  long samples = 0;
  for (auto _ : st) {
    const ClosedLoopResult result = RunClosedLoop(run.config, nullptr);
    benchmark::DoNotOptimize(result.samples);
    samples = result.samples;
  }
  PerSample(st, static_cast<size_t>(samples));
}
BENCHMARK(BM_ClosedLoop)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stewart

BENCHMARK_MAIN();
