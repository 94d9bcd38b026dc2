// Cost of the platform EKF per sample: one Predict (RK4 step with one
// differentiated and three plain ẋ evaluations, Φ by a cubic series, P⁻ =
// ΦPΦᵀ + Q) and one Update (9×9 Cholesky, Joseph form), at Δt = 1 ms.
#include <random>

#include <benchmark/benchmark.h>

#include "stewart/estimation/platform_filter.h"
#include "stewart/model/dynamics.h"
#include "stewart/model/kinematics.h"

namespace stewart {
namespace {

constexpr double kDt = 1e-3;  // s

// A loaded platform in motion, off home: the work per step does not depend
// on the values, but a state with every coupling non-zero keeps the
// arithmetic representative (no structural zeros from a state at rest).
struct Scenario {
  PlatformModel model;
  Vector18d truth;
  Vector6d u;
  Vector9d y;
  PlatformEkf ekf;

  static Scenario Make() {
    const PlatformModel model;
    Vector18d truth;
    truth << 0.02, -0.01, 1.03, 0.05, -0.03, 0.08,  // t (m), θ (rad)
        0.05, -0.02, 0.01, 0.1, -0.05, 0.2,         // ṫ (m/s), ω (rad/s)
        3.0, -2.0, -5.0, 0.1, 0.05, 0.03;           // f (N), r (m)
    const Vector6d u = CalcHoverForces(model, model.home()) +
                       (Vector6d() << 0.5, -0.3, 0.2, 0.1, -0.4, 0.3).finished();
    const Vector9d y = CalcMeasurement(model, truth);
    PlatformEkf ekf = MakePlatformEkf(model, {}, {}, y);
    // Converge the filter to the (frozen) truth so that P is a steady one.
    for (int k = 0; k < 500; ++k) {
      if (k > 0) ekf.Predict(u, kDt);
      ekf.Update(y);
    }
    ekf.set_state(truth);
    return Scenario{model, truth, u, y, ekf};
  }
};

// Predict + Update from the same prior every iteration (the copy keeps the
// state from drifting over millions of iterations; BM_EkfCopy measures it).
void BM_EkfStep(benchmark::State& st) {
  const Scenario s = Scenario::Make();
  for (auto _ : st) {
    PlatformEkf ekf = s.ekf;
    ekf.Predict(s.u, kDt);
    auto result = ekf.Update(s.y);
    benchmark::DoNotOptimize(result);
    benchmark::DoNotOptimize(ekf.state().data());
  }
}
BENCHMARK(BM_EkfStep);

void BM_EkfPredict(benchmark::State& st) {
  const Scenario s = Scenario::Make();
  for (auto _ : st) {
    PlatformEkf ekf = s.ekf;
    benchmark::DoNotOptimize(ekf.Predict(s.u, kDt));
    benchmark::DoNotOptimize(ekf.covariance().data());
  }
}
BENCHMARK(BM_EkfPredict);

void BM_EkfUpdate(benchmark::State& st) {
  const Scenario s = Scenario::Make();
  for (auto _ : st) {
    PlatformEkf ekf = s.ekf;
    auto result = ekf.Update(s.y);
    benchmark::DoNotOptimize(result);
    benchmark::DoNotOptimize(ekf.covariance().data());
  }
}
BENCHMARK(BM_EkfUpdate);

// The filter copy the benchmarks above include (three 18×18 and one 9×9
// matrix, plus the PlatformModel).
void BM_EkfCopy(benchmark::State& st) {
  const Scenario s = Scenario::Make();
  for (auto _ : st) {
    PlatformEkf ekf = s.ekf;
    benchmark::DoNotOptimize(ekf.covariance().data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EkfCopy);

// The model's prediction alone, without the covariance propagation.
void BM_PlatformModelPredictWithPhi(benchmark::State& st) {
  const Scenario s = Scenario::Make();
  Matrix18d Phi;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.ekf.model().Predict(s.truth, s.u, kDt, &Phi));
    benchmark::DoNotOptimize(Phi.data());
  }
}
BENCHMARK(BM_PlatformModelPredictWithPhi);

}  // namespace
}  // namespace stewart

BENCHMARK_MAIN();
