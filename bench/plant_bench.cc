// Cost of the plant: one 1 ms sample (CvodePlant::Advance, which restarts
// CVODE) with BDF and with Adams, and one evaluation of χ̇.
#include <benchmark/benchmark.h>

#include "stewart/model/dynamics.h"
#include "stewart/sim/cvode_plant.h"

namespace stewart {
namespace {

constexpr double kSample = 1e-3;  // s

const Vector3d kForce(1, -0.5, 7);  // N, in W
const Vector3d kPoint(0.1, 0, 0);   // m, from the platform origin

Vector12d HomeAtRest(const PlatformModel& model) {
  Vector12d chi = Vector12d::Zero();
  chi.head<6>() = model.home();
  return chi;
}

ExternalLoad BenchLoad() {
  return ExternalLoad{[](double) { return kForce; }, [](double) { return kPoint; }, {}};
}

// A moving state: home under u₀ with the force applied for 50 ms, so the
// platform has velocity and angular velocity and the dynamics are not at rest.
Vector12d RealisticState(const PlatformModel& model, const Vector6d& u0) {
  CvodePlant plant(model, PlantOptions{}, HomeAtRest(model), 0);
  plant.Advance(0.05, u0, BenchLoad());
  return plant.state();
}

void BM_PlantSample(benchmark::State& bench_state, PlantOptions::Method method) {
  const PlatformModel model;
  const Vector6d u0 = CalcHoverForces(model, model.home());
  const Vector12d chi0 = RealisticState(model, u0);
  const ExternalLoad load = BenchLoad();
  PlantOptions options;
  options.method = method;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  CvodePlant plant(model, options, chi0, 0);
  for (auto _ : bench_state) {
    // Restart from the same state each time so every sample costs the same;
    // Reset only copies the state (Advance does the CVODE re-init anyway).
    plant.Reset(chi0, 0);
    Status status = plant.Advance(kSample, u0, load);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(plant.state().data());
  }
  const IntegratorCounters c = plant.counters();
  const double samples = static_cast<double>(c.reinits);
  bench_state.counters["steps/sample"] = c.steps / samples;
  bench_state.counters["f/sample"] = c.rhs_evals / samples;
}
BENCHMARK_CAPTURE(BM_PlantSample, Bdf, PlantOptions::Method::kBdf)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlantSample, Adams, PlantOptions::Method::kAdams)
    ->Unit(benchmark::kMicrosecond);

void BM_StateDerivative(benchmark::State& bench_state) {
  const PlatformModel model;
  const Vector6d u0 = CalcHoverForces(model, model.home());
  Vector12d chi = RealisticState(model, u0);
  for (auto _ : bench_state) {
    benchmark::DoNotOptimize(chi.data());
    Vector12d chi_dot = CalcStateDerivative(model, chi, u0, kForce, kPoint);
    benchmark::DoNotOptimize(chi_dot.data());
  }
}
BENCHMARK(BM_StateDerivative);

}  // namespace
}  // namespace stewart

BENCHMARK_MAIN();
