// The LU factorisation of the plant's 12×12 Newton matrix I − γJ (BDF),
// done column by column as SUNDIALS' denseGETRF and denseGETRS do it: the
// largest |entry| of the column as pivot (the first on ties), whole-row
// interchanges, multipliers scaled by the reciprocal of the pivot, then the
// same substitutions. Same operations in the same order, so the same
// rounding, at a fixed size (see newton_solver.h for why). Eigen only.
#pragma once

#include <array>
#include <cmath>
#include <utility>

#include "stewart/model/types.h"

namespace stewart::cvode {

constexpr int kN = state::kPlantSize;  // order of the Newton systems

class NewtonLu {
 public:
  // Factors `a`; false when a pivot is exactly zero (`a` singular). The
  // column updates skip a zero a_kj, as SUNDIALS does: I − γJ is sparse
  // enough (ṫ = v alone fills rows 0–2) for that to skip most of them.
  bool Factor(const Matrix12d& a) {
    lu_ = a;
    double* col[kN];
    for (int j = 0; j < kN; ++j) col[j] = lu_.data() + kN * j;
    for (int k = 0; k < kN; ++k) {
      int p = k;
      for (int i = k + 1; i < kN; ++i) {
        if (std::abs(col[k][i]) > std::abs(col[k][p])) p = i;
      }
      pivot_[k] = p;
      if (col[k][p] == 0.0) return false;
      if (p != k) {
        for (int j = 0; j < kN; ++j) std::swap(col[j][k], col[j][p]);
      }
      const double scale = 1.0 / col[k][k];
      for (int i = k + 1; i < kN; ++i) col[k][i] *= scale;
      for (int j = k + 1; j < kN; ++j) {
        const double a_kj = col[j][k];
        if (a_kj == 0.0) continue;
        for (int i = k + 1; i < kN; ++i) col[j][i] -= a_kj * col[k][i];
      }
    }
    return true;
  }

  // b ← A⁻¹ b for the A of the last successful Factor. Unrolled (~130
  // multiply-adds, a few kB of code): it runs ~10 times a sample, and loops
  // of a dozen entries would spend as much on their bookkeeping as on the
  // arithmetic.
  void Solve(double* b) const {
    for (int k = 0; k < kN; ++k) std::swap(b[k], b[pivot_[k]]);
#pragma GCC unroll 12
    for (int k = 0; k < kN - 1; ++k) {  // L (unit diagonal)
      const double b_k = b[k];
#pragma GCC unroll 12
      for (int i = k + 1; i < kN; ++i) b[i] -= lu_(i, k) * b_k;
    }
#pragma GCC unroll 12
    for (int k = kN - 1; k > 0; --k) {  // U
      b[k] /= lu_(k, k);
      const double b_k = b[k];
#pragma GCC unroll 12
      for (int i = 0; i < k; ++i) b[i] -= lu_(i, k) * b_k;
    }
    b[0] /= lu_(0, 0);
  }

 private:
  Matrix12d lu_;               // L below the diagonal (unit diagonal implied), U on and above
  std::array<int, kN> pivot_;  // row interchanged with row k at step k
};

}  // namespace stewart::cvode
