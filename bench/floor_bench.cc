// The dense floor of one closed-loop sample: what one sample must
// cost at least if done by hand with Eigen fixed-size matrices, compiled at
// -O2 (bench/CMakeLists.txt):
//   1. one RK4 step of the plant χ̇ = CalcStateDerivative(model, χ, u, f, r)
//      over Δt = 1 ms (four evaluations of the library's double dynamics,
//      model/dynamics.cc, the one the plant uses; the reference platform of
//      model/platform_model.h; doc/model.md "Dynamics");
//   2. the covariance prediction P⁻ = Φ P Φᵀ + Q with a dense 18×18
//      Φ = I + A Δt (first order in Δt; A dense 18×18);
//   3. a dense 9-measurement Joseph update: S = H P Hᵀ + R (LLT),
//      K = P Hᵀ S⁻¹, x⁺ = x + K (y − H x),
//      P⁺ = (I − K H) P (I − K H)ᵀ + K R Kᵀ (doc/model.md "Filter").
// The plant's state and the filter's x and P are fed back from one sample to
// the next, and every result goes through benchmark::DoNotOptimize, so that
// none of the work can be hoisted out of the loop or dropped.
#include <random>

#include <benchmark/benchmark.h>
#include <Eigen/Cholesky>

#include "stewart/model/dynamics.h"
#include "stewart/model/platform_model.h"

namespace stewart {
namespace {

constexpr double kDt = 1e-3;        // s, the paper's sample period
constexpr int kRestartEvery = 100;  // samples (0.1 s) before the plant restarts at χ₀

using Matrix9x18d = Mat<double, 9, 18>;
using Matrix18x9d = Mat<double, 18, 9>;
using Matrix9d = Mat<double, 9, 9>;

const Vector3d kForce(1, -0.5, 7);  // N, in W: the paper's force
const Vector3d kPoint(0.1, 0, 0);   // m, from the platform origin

// χ̇ by the library's CalcStateDerivative(double) overload, the same double
// dynamics the plant integrates (sim/cvode/cvode_plant.cc): the floor is four
// evaluations of the plant's χ̇, whatever makes that χ̇ cheap.
Vector12d Derivative(const PlatformModel& model, const Vector12d& chi, const Vector6d& u) {
  return CalcStateDerivative(model, chi, u, kForce, kPoint);
}

// One classical RK4 step: four evaluations of χ̇ under a held u.
Vector12d Rk4Step(const PlatformModel& model, const Vector12d& chi, const Vector6d& u) {
  const Vector12d k1 = Derivative(model, chi, u);
  const Vector12d k2 = Derivative(model, chi + 0.5 * kDt * k1, u);
  const Vector12d k3 = Derivative(model, chi + 0.5 * kDt * k2, u);
  const Vector12d k4 = Derivative(model, chi + kDt * k3, u);
  return chi + (kDt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// The filter's matrices: a dense, stable A (−I plus small random couplings,
// so P settles instead of growing over millions of samples), a dense H of
// full row rank, and diagonal Q, R of the magnitudes of the paper's filter.
struct FloorFilter {
  Matrix18d A;
  Matrix9x18d H;
  Matrix18d Q = 1e-8 * Matrix18d::Identity();
  Matrix9d R = 1e-6 * Matrix9d::Identity();
  Vector18d x = Vector18d::Zero();
  Matrix18d P = 1e-2 * Matrix18d::Identity();

  static FloorFilter Make() {
    std::mt19937 rng(16);  // fixed seed: the same matrices every run
    std::uniform_real_distribution<double> coupling(-0.1, 0.1);
    FloorFilter filter;
    filter.A = -Matrix18d::Identity() + Matrix18d::NullaryExpr([&] { return coupling(rng); });
    filter.H = Matrix9x18d::NullaryExpr([&] { return coupling(rng); });
    filter.H.leftCols<9>() += Matrix9d::Identity();
    return filter;
  }

  // P⁻ = Φ P Φᵀ + Q with Φ = I + A Δt (the state prediction is the plant's RK4).
  void Predict() {
    const Matrix18d Phi = Matrix18d::Identity() + A * kDt;
    P = Phi * P * Phi.transpose() + Q;
  }

  // The Joseph update with y (9).
  void Update(const Vector9d& y) {
    const Matrix18x9d PHt = P * H.transpose();
    const Matrix9d S = H * PHt + R;
    const Eigen::LLT<Matrix9d> llt(S);
    const Matrix18x9d K = llt.solve(PHt.transpose()).transpose();  // K = P Hᵀ S⁻¹ (S symmetric)
    x += K * (y - H * x);
    const Matrix18d I_KH = Matrix18d::Identity() - K * H;
    P = I_KH * P * I_KH.transpose() + K * R * K.transpose();
  }
};

// A moving start: home under the hover forces plus a small unbalance, and a
// twist, so that the dynamics have every coupling non-zero.
Vector12d MovingStart(const PlatformModel& model) {
  Vector12d chi0;
  chi0.head<6>() = model.home();
  chi0.tail<6>() << 0.05, -0.02, 0.01, 0.1, -0.05, 0.2;  // ṫ (m/s), ω (rad/s)
  return chi0;
}

void BM_FloorSample(benchmark::State& bench_state) {
  const PlatformModel model;
  const Vector6d u = CalcHoverForces(model, model.home()) +
                     (Vector6d() << 0.5, -0.3, 0.2, 0.1, -0.4, 0.3).finished();
  const Vector12d chi0 = MovingStart(model);
  Vector12d chi = chi0;
  FloorFilter filter = FloorFilter::Make();
  long k = 0;
  for (auto _ : bench_state) {
    // Restart the open-loop plant now and then so that it stays near home
    // (the push is 7 N on 1.5 kg: 2 cm in 0.1 s); a copy of 12 doubles.
    if (++k % kRestartEvery == 0) chi = chi0;
    chi = Rk4Step(model, chi, u);
    benchmark::DoNotOptimize(chi.data());
    filter.Predict();
    filter.Update(chi.head<9>());  // the measurement depends on the plant step
    benchmark::DoNotOptimize(filter.x.data());
    benchmark::DoNotOptimize(filter.P.data());
  }
  bench_state.counters["P_trace"] = filter.P.trace();  // shows P settled (finite, > 0)
}
BENCHMARK(BM_FloorSample)->Unit(benchmark::kMicrosecond);
// A fixed count, for instruction counts (scripts/bench_speed.py --callgrind
// divides the function's inclusive instructions by it).
BENCHMARK(BM_FloorSample)->Iterations(10000)->Unit(benchmark::kMicrosecond);

// The three parts alone (the same work as one floor sample, split).
void BM_FloorRk4(benchmark::State& bench_state) {
  const PlatformModel model;
  const Vector6d u = CalcHoverForces(model, model.home());
  const Vector12d chi0 = MovingStart(model);
  Vector12d chi = chi0;
  long k = 0;
  for (auto _ : bench_state) {
    if (++k % kRestartEvery == 0) chi = chi0;
    chi = Rk4Step(model, chi, u);
    benchmark::DoNotOptimize(chi.data());
  }
}
BENCHMARK(BM_FloorRk4)->Unit(benchmark::kMicrosecond);

void BM_FloorPredict(benchmark::State& bench_state) {
  FloorFilter filter = FloorFilter::Make();
  for (auto _ : bench_state) {
    filter.Predict();
    benchmark::DoNotOptimize(filter.P.data());  // Φ is contracting: P settles
  }
}
BENCHMARK(BM_FloorPredict)->Unit(benchmark::kMicrosecond);

void BM_FloorJosephUpdate(benchmark::State& bench_state) {
  FloorFilter filter = FloorFilter::Make();
  Vector9d y = Vector9d::Constant(0.01);
  for (auto _ : bench_state) {
    filter.P += filter.Q;  // a stand-in for the prediction, so P does not collapse
    benchmark::DoNotOptimize(y.data());
    filter.Update(y);
    benchmark::DoNotOptimize(filter.x.data());
    benchmark::DoNotOptimize(filter.P.data());
  }
}
BENCHMARK(BM_FloorJosephUpdate)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace stewart

BENCHMARK_MAIN();
