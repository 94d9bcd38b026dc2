// CPU time of the paper's 8 s step (feedforward on, no trace) with the EKF
// and with the multiple-hypothesis EKF, and their ratio measured in one run
// (the target: mh-ekf ≤ 1.6× the ekf). Run: build/bench/mh_ekf_bench.
#include <ctime>

#include <benchmark/benchmark.h>

#include "stewart/sim/closed_loop.h"
#include "stewart/sim/scenario.h"

namespace {

using stewart::EstimatorOptions;

stewart::ScenarioConfig Step(EstimatorOptions::Kind kind) {
  stewart::ScenarioConfig config = stewart::PaperScenario("step-with-feedforward");
  config.estimator.kind = kind;
  return config;
}

double CpuSeconds(const stewart::ScenarioConfig& config) {
  const std::clock_t start = std::clock();
  const auto result = stewart::RunClosedLoop(config, nullptr);
  benchmark::DoNotOptimize(result.samples);
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

// Arg 0: ekf, 1: mh-ekf.
void BM_Step(benchmark::State& state) {
  const auto config =
      Step(state.range(0) == 0 ? EstimatorOptions::Kind::kEkf : EstimatorOptions::Kind::kMhEkf);
  for (auto _ : state) benchmark::DoNotOptimize(stewart::RunClosedLoop(config, nullptr).samples);
}
BENCHMARK(BM_Step)->ArgName("mh")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Both kinds alternately in each iteration; counter mh_over_ekf = Σ CPU(mh) / Σ CPU(ekf).
void BM_StepRatio(benchmark::State& state) {
  const auto ekf = Step(EstimatorOptions::Kind::kEkf);
  const auto mh = Step(EstimatorOptions::Kind::kMhEkf);
  double t_ekf = 0, t_mh = 0;
  for (auto _ : state) {
    t_ekf += CpuSeconds(ekf);
    t_mh += CpuSeconds(mh);
  }
  state.counters["ekf_s"] = t_ekf / static_cast<double>(state.iterations());
  state.counters["mh_s"] = t_mh / static_cast<double>(state.iterations());
  state.counters["mh_over_ekf"] = t_mh / t_ekf;
}
BENCHMARK(BM_StepRatio)->Iterations(5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
