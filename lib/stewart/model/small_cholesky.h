// A Cholesky factorisation of small fixed-size symmetric matrices written as
// plain loops (no blocking, no dynamic-size blocks): for the per-sample
// checks of the closed loop (issue #16), where Eigen::LLT's general code
// costs more than the arithmetic. In model/, the lowest folder, so that
// estimation/ and sim/ can both use it.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace stewart {

/// Factors the symmetric matrix whose lower triangle is in `*a` as L·Lᵀ, in
/// place: on return the lower triangle of `*a` holds L (the strict upper
/// triangle is not read and is left as it was). Returns false, leaving `*a`
/// partly overwritten, as soon as a pivot is not > 0 (the matrix is not
/// numerically positive definite, or holds a NaN).
template <int N>
bool CholeskyInPlace(Eigen::Matrix<double, N, N>* a) {
  static_assert(N > 0, "fixed-size matrices only");
  Eigen::Matrix<double, N, N>& m = *a;
  for (int j = 0; j < N; ++j) {
    double d = m(j, j);
    for (int k = 0; k < j; ++k) d -= m(j, k) * m(j, k);
    if (!(d > 0)) return false;  // also false for NaN
    const double l_jj = std::sqrt(d);
    m(j, j) = l_jj;
    const double inv = 1.0 / l_jj;
    for (int i = j + 1; i < N; ++i) {
      double s = m(i, j);
      for (int k = 0; k < j; ++k) s -= m(i, k) * m(j, k);
      m(i, j) = s * inv;
    }
  }
  return true;
}

/// Whether the symmetric matrix `a` (its lower triangle is read) is
/// numerically positive definite: its Cholesky factorisation completes.
template <int N>
bool IsPositiveDefinite(Eigen::Matrix<double, N, N> a) {
  return CholeskyInPlace<N>(&a);
}

}  // namespace stewart
