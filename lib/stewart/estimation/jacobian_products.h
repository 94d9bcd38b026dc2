// Products with M = ∂χ̇/∂x Δt (CalcClosedFormJ_chidot_x, model/augmented_model.h)
// that skip its structural zeros, for the series Φ = I + (I + M₁₁/2 +
// M₁₁²/6) M₁ of both filters' predictions: the dense products would
// multiply mostly zeros.
//
// In 3×3 blocks, rows χ̇ = [ṫ; θ̇; ẗ; ω̇] and columns x = [t; θ; ṫ; ω; f; r]:
//
//        t  θ  ṫ  ω  f  r
//   ṫ  [ 0  0  I  0  0  0 ]      θ̇ = E(θ)⁻¹ω depends on θ and ω only;
//   θ̇  [ 0  X  0  X  0  0 ]      ẗ = F/m on the pose and f (no velocity);
//   ẗ  [ X  X  0  0  X  0 ]      ω̇ on the pose, ω, f and r.
//   ω̇  [ X  X  0  X  X  X ]
//
// The function sets those zeros exactly (it starts from Zero() and fills the
// other blocks; tests/estimation/jacobian_products_test.cc checks it at
// random states), so the products below are ProductByColumns's
// (common/small_products.h) with the terms whose factor is a structural zero left
// out: the same sums of the same products in the same order (k ascending),
// equal to the dense ones up to the sign of an exact zero, with about half
// the multiply-adds.
#pragma once

#include <Eigen/Core>

#include "stewart/model/types.h"

namespace stewart {
namespace internal {

/// M B (12 × n) for M with the structure above (its left 12 columns) and
/// any B (12 × n): column k of M adds to its non-zero rows only.
template <int n>
Eigen::Matrix<double, 12, n> MotionJacobianTimes(const Matrix12d& M,
                                                 const Eigen::Matrix<double, 12, n>& B) {
  Eigen::Matrix<double, 12, n> out;
  for (int j = 0; j < n; ++j) {
    Vector12d column;
    column.head<6>().setZero();
    column.tail<6>() = M.col(0).tail<6>() * B(0, j);  // t: rows ẗ, ω̇
    for (int k = 1; k < 3; ++k) column.tail<6>() += M.col(k).tail<6>() * B(k, j);
    for (int k = 3; k < 6; ++k) column.tail<9>() += M.col(k).tail<9>() * B(k, j);  // θ: θ̇, ẗ, ω̇
    for (int k = 6; k < 9; ++k) column(k - 6) += M(k - 6, k) * B(k, j);  // ṫ: its row of ṫ
    for (int k = 9; k < 12; ++k) {                                       // ω: rows θ̇, ω̇
      column.segment<3>(3) += M.col(k).segment<3>(3) * B(k, j);
      column.tail<3>() += M.col(k).tail<3>() * B(k, j);
    }
    out.col(j) = column;
  }
  return out;
}

/// Column j of A M for any A (12 × 12) and M (12 × n, n = 12 or 18) with the
/// structure above: A's columns summed over the non-zero rows of M's column
/// j only.
template <int n>
Vector12d TimesMotionJacobianColumn(const Matrix12d& A, const Eigen::Matrix<double, 12, n>& M,
                                    int j) {
  static_assert(n == 12 || n == 18, "M is ∂χ̇/∂χ Δt (12 columns) or ∂χ̇/∂x Δt (18)");
  const auto sum_rows = [&](int first, int last, Vector12d* column) {
    for (int k = first; k < last; ++k) *column += A.col(k) * M(k, j);
  };
  Vector12d column;
  switch (j / 3) {
    case 0:  // t
    case 4:  // f: rows ẗ, ω̇
      column = A.col(6) * M(6, j);
      sum_rows(7, 12, &column);
      break;
    case 1:  // θ: rows θ̇, ẗ, ω̇
      column = A.col(3) * M(3, j);
      sum_rows(4, 12, &column);
      break;
    case 2:  // ṫ: its row of ṫ
      column = A.col(j - 6) * M(j - 6, j);
      break;
    case 3:  // ω: rows θ̇, ω̇
      column = A.col(3) * M(3, j);
      sum_rows(4, 6, &column);
      sum_rows(9, 12, &column);
      break;
    default:  // r: rows ω̇
      column = A.col(9) * M(9, j);
      sum_rows(10, 12, &column);
      break;
  }
  return column;
}

/// A M (12 × n), column by column (TimesMotionJacobianColumn).
template <int n>
Eigen::Matrix<double, 12, n> TimesMotionJacobian(const Matrix12d& A,
                                                 const Eigen::Matrix<double, 12, n>& M) {
  Eigen::Matrix<double, 12, n> out;
  for (int j = 0; j < n; ++j) out.col(j) = TimesMotionJacobianColumn(A, M, j);
  return out;
}

/// I + M₁₁/2 + M₁₁²/6, as I + M₁₁ (I/2 + M₁₁/6), for M₁₁ = ∂χ̇/∂χ Δt.
inline Matrix12d MotionSeries(const Matrix12d& M11) {
  const Matrix12d I = Matrix12d::Identity();
  return I + MotionJacobianTimes(M11, Matrix12d(0.5 * I + M11 / 6.0));
}

/// (I + M₁₁/2 + M₁₁²/6) M (12 × n), M₁₁ = M's left 12 columns: the series
/// term of Φ = I + [(I + M₁₁/2 + M₁₁²/6) M; 0] in both filters' predictions
/// (M = M₁ of the 18-state filter, or M₁₁ itself for the 12-state one).
template <int n>
Eigen::Matrix<double, 12, n> SeriesTimesMotionJacobian(const Eigen::Matrix<double, 12, n>& M) {
  return TimesMotionJacobian(MotionSeries(M.template leftCols<12>()), M);
}

}  // namespace internal
}  // namespace stewart
