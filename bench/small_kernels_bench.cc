// The small linear-algebra kernels of common/ against Eigen's own at the
// filters' sizes: the loop Cholesky (common/small_cholesky.h) against
// Eigen::LLT, and the column products (common/small_products.h) against
// Eigen's lazyProduct and its default product (GEMM from about 12×12 on).
// doc/benchmarks.md "The small linear-algebra kernels" gives the figures.
#include <random>

#include <benchmark/benchmark.h>
#include <Eigen/Dense>

#include "stewart/common/small_cholesky.h"
#include "stewart/common/small_products.h"

namespace stewart {
namespace {

template <int r, int c>
Eigen::Matrix<double, r, c> Random(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  Eigen::Matrix<double, r, c> m;
  for (int j = 0; j < c; ++j) {
    for (int i = 0; i < r; ++i) m(i, j) = d(rng);
  }
  return m;
}

// A well-conditioned symmetric positive definite n × n matrix.
template <int n>
Eigen::Matrix<double, n, n> SymmetricPositiveDefinite() {
  const Eigen::Matrix<double, n, n> B = Random<n, n>(n);
  return B * B.transpose() + n * Eigen::Matrix<double, n, n>::Identity();
}

template <int n>
void BM_LoopCholesky(benchmark::State& st) {
  const Eigen::Matrix<double, n, n> A = SymmetricPositiveDefinite<n>();
  for (auto _ : st) {
    Eigen::Matrix<double, n, n> L = A;
    benchmark::DoNotOptimize(L.data());
    benchmark::DoNotOptimize(FactorCholeskyInPlace(&L));
    benchmark::ClobberMemory();
  }
}
BENCHMARK_TEMPLATE(BM_LoopCholesky, 6);
BENCHMARK_TEMPLATE(BM_LoopCholesky, 12);
BENCHMARK_TEMPLATE(BM_LoopCholesky, 18);

template <int n>
void BM_EigenLlt(benchmark::State& st) {
  const Eigen::Matrix<double, n, n> A = SymmetricPositiveDefinite<n>();
  for (auto _ : st) {
    Eigen::Matrix<double, n, n> M = A;
    benchmark::DoNotOptimize(M.data());
    const Eigen::LLT<Eigen::Matrix<double, n, n>> llt(M);
    benchmark::DoNotOptimize(llt.info());
    benchmark::ClobberMemory();
  }
}
BENCHMARK_TEMPLATE(BM_EigenLlt, 6);
BENCHMARK_TEMPLATE(BM_EigenLlt, 12);
BENCHMARK_TEMPLATE(BM_EigenLlt, 18);

// 12×18 · 18×18, the reduced covariance propagation's Φ₁ P.
void BM_ProductByColumns(benchmark::State& st) {
  const auto A = Random<12, 18>(1);
  const auto B = Random<18, 18>(2);
  for (auto _ : st) {
    Eigen::Matrix<double, 12, 18> out = internal::ProductByColumns(A, B);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ProductByColumns);

void BM_EigenLazyProduct(benchmark::State& st) {
  const auto A = Random<12, 18>(1);
  const auto B = Random<18, 18>(2);
  for (auto _ : st) {
    Eigen::Matrix<double, 12, 18> out = A.lazyProduct(B);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EigenLazyProduct);

void BM_EigenProduct(benchmark::State& st) {
  const auto A = Random<12, 18>(1);
  const auto B = Random<18, 18>(2);
  for (auto _ : st) {
    Eigen::Matrix<double, 12, 18> out = A * B;
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EigenProduct);

// The lower triangle of 18×9 · (18×9)ᵀ (the Joseph form's K R Kᵀ), against
// Eigen's full product.
void BM_AddLowerProduct(benchmark::State& st) {
  const auto U = Random<18, 9>(3);
  const auto V = Random<18, 9>(4);
  for (auto _ : st) {
    Eigen::Matrix<double, 18, 18> out = Eigen::Matrix<double, 18, 18>::Zero();
    internal::AddLowerProduct(U, V, &out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_AddLowerProduct);

void BM_EigenOuterProduct(benchmark::State& st) {
  const auto U = Random<18, 9>(3);
  const auto V = Random<18, 9>(4);
  for (auto _ : st) {
    Eigen::Matrix<double, 18, 18> out = U * V.transpose();
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EigenOuterProduct);

}  // namespace
}  // namespace stewart

BENCHMARK_MAIN();
