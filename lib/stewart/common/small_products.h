// Matrix products at the filter's fixed sizes (9–18), written so that the
// compiler keeps them in registers: Eigen's blocked GEMM kernel packs its
// operands and its coefficient-based lazyProduct does not unroll past ~9
// terms, both costing well above their multiply-adds here (doc/benchmarks.md
// "The small linear-algebra kernels").
#pragma once

#include <Eigen/Core>

namespace stewart {
namespace internal {

/// A B (r × n), column by column: out(:, j) = Σ_k A(:, k) B(k, j) with a
/// fixed-size column accumulator (the same sums as A B, k ascending).
template <int r, int c, class DerivedB>
Eigen::Matrix<double, r, DerivedB::ColsAtCompileTime> ProductByColumns(
    const Eigen::Matrix<double, r, c>& A, const Eigen::MatrixBase<DerivedB>& B) {
  constexpr int n = DerivedB::ColsAtCompileTime;
  static_assert(DerivedB::RowsAtCompileTime == c && n > 0, "ProductByColumns: B must be c × n");
  Eigen::Matrix<double, r, n> out;
  for (int j = 0; j < n; ++j) {
    Eigen::Matrix<double, r, 1> column = A.col(0) * B(0, j);
    for (int k = 1; k < c; ++k) column += A.col(k) * B(k, j);
    out.col(j) = column;
  }
  return out;
}

/// The block size AddLowerProduct splits r into, and the chunk of the inner
/// dimension c it sums at once (lazyProduct unrolls up to ~9 terms).
constexpr int LowerBlockSize(int r) {
  return r % 6 == 0 ? 6 : r % 4 == 0 ? 4 : r % 3 == 0 ? 3 : r % 2 == 0 ? 2 : 1;
}
constexpr int InnerChunk(int c) { return c % 9 == 0 ? 9 : c % 6 == 0 ? 6 : c; }

/// *out += U Vᵀ on and below the diagonal blocks (U, V r × c; out r × r),
/// by square blocks of LowerBlockSize(r): the lower triangle of U Vᵀ plus
/// the upper halves of its diagonal blocks; the strictly upper blocks are
/// left unchanged (MirrorLower them).
template <int r, int c>
void AddLowerProduct(const Eigen::Matrix<double, r, c>& U, const Eigen::Matrix<double, r, c>& V,
                     Eigen::Matrix<double, r, r>* out) {
  constexpr int b = LowerBlockSize(r);
  constexpr int k = InnerChunk(c);
  for (int J = 0; J < r; J += b) {
    for (int I = J; I < r; I += b) {
      Eigen::Matrix<double, b, b> block = out->template block<b, b>(I, J);
      for (int k0 = 0; k0 < c; k0 += k) {
        block.noalias() +=
            U.template block<b, k>(I, k0).lazyProduct(V.template block<b, k>(J, k0).transpose());
      }
      out->template block<b, b>(I, J) = block;
    }
  }
}

/// Copies the strict lower triangle of *M onto its upper one: *M becomes
/// exactly symmetric. By Eigen's selfAdjointView: the hand-written loop
/// m[j + n i] = m[i + n j] is miscompiled by GCC 12.2 at -O1 for n = 4 and
/// 8 (the copy dropped; tests/estimation/small_matrix_test.cc checks it).
template <int n>
void MirrorLower(Eigen::Matrix<double, n, n>* M) {
  const Eigen::Matrix<double, n, n> symmetric = M->template selfadjointView<Eigen::Lower>();
  *M = symmetric;
}

}  // namespace internal
}  // namespace stewart
