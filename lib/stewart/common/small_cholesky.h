// The Cholesky factorisation A = LLᵀ of a small fixed-size symmetric matrix,
// written out as loops, and the quadratic form eᵀA⁻¹e from its factor: the
// filter's S = HP⁻Hᵀ + R (9×9), the estimator's positive-definiteness check
// of P (18×18), the motion NEES (12×12) and the validity monitor's
// conditioning certificate (6×6). In common/, below every folder that uses
// it. Eigen's LLT works on dynamic-size blocks, computes the L1 norm and
// solves through its general triangular kernels: at the filters' 12×12 and
// 18×18 it costs more (doc/benchmarks.md "The small linear-algebra kernels").
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace stewart {

namespace internal {

// Column k of L and the columns after it, each over its rows k … n − 1
// only, a fixed-size tail of m = n − k rows (FactorCholeskyInPlace).
template <int n, int k>
bool FactorCholeskyColumns(Eigen::Matrix<double, n, n>& L) {
  if constexpr (k == n) {
    return true;
  } else {
    constexpr int m = n - k;
    Eigen::Matrix<double, m, 1> column = L.col(k).template tail<m>();
    for (int j = 0; j < k; ++j) column -= L.col(j).template tail<m>() * L(k, j);
    const double pivot = column(0);
    if (!(pivot > 0.0)) return false;
    const double l_kk = std::sqrt(pivot);
    column /= l_kk;
    column(0) = l_kk;
    L.col(k).template tail<m>() = column;
    return FactorCholeskyColumns<n, k + 1>(L);
  }
}

}  // namespace internal

/// Replaces the lower triangle of *A (n × n, symmetric; only its lower
/// triangle is read) by the factor L of A = LLᵀ; the strict upper triangle
/// is left as it was (read the result as the lower-triangular L).
/// Left-looking, column by column: column k of L is
/// (A(k:n, k) − Σ_{j<k} L(k:n, j) L(k, j)) / L(k, k), j ascending, each
/// term an operation on the column's rows k … n − 1 as a segment whose
/// length is known at compile time (one instantiation a column). Rows
/// above k are never touched, which makes it cheaper than Eigen's LLT at
/// 12×12 and 18×18 (doc/benchmarks.md "The small linear-algebra kernels").
/// Returns false, *A then partially overwritten, when a pivot is not > 0
/// (A not positive definite, or NaN): the verdict of
/// Eigen::LLT's info() for finite A.
template <int n>
bool FactorCholeskyInPlace(Eigen::Matrix<double, n, n>* A) {
  return internal::FactorCholeskyColumns<n, 0>(*A);
}

/// eᵀ(LLᵀ)⁻¹e = |z|² with Lz = e (forward substitution only), for the lower
/// factor L of FactorCholeskyInPlace (its lower triangle only is read). L
/// may be the factor of a larger N × N matrix: its leading n × n block is
/// then read, which is, bit for bit, the factor of that matrix's leading
/// n × n block (column k of L comes from columns 0 … k alone, element by
/// element in the same order).
template <int n, int N>
double InverseQuadraticForm(const Eigen::Matrix<double, N, N>& L,
                            const Eigen::Matrix<double, n, 1>& e) {
  static_assert(n <= N, "the factor is at least as large as the vector");
  Eigen::Matrix<double, n, 1> w = e;
  double sum = 0.0;
  for (int j = 0; j < n; ++j) {
    const double z_j = w(j) / L(j, j);
    sum += z_j * z_j;
    for (int i = j + 1; i < n; ++i) w(i) -= L(i, j) * z_j;
  }
  return sum;
}

/// Whether the symmetric `A` (its lower triangle is read) is numerically
/// positive definite: FactorCholeskyInPlace completes (false for a NaN).
template <int n>
bool IsPositiveDefinite(Eigen::Matrix<double, n, n> A) {
  return FactorCholeskyInPlace(&A);
}

}  // namespace stewart
