// The Newton iteration's linear algebra for CVODE's BDF (plant.method: bdf):
// the matrix I − γJ as a fixed-size Eigen matrix and its LU, as a SUNMatrix
// and a SUNLinearSolver. Split from cvode_plant.cc.
#include "stewart/sim/cvode/newton_solver.h"

#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>

namespace stewart {
namespace cvode_detail {
namespace {

// The Newton systems (I − γJ) x = b of BDF, solved directly on the 12×12
// matrix. SUNDIALS' dense SUNMatrix and SUNLinSol_Dense, built without
// optimisation and written for any n, took ~120k of the ~270k instructions
// of a 1 ms sample (callgrind) for the J copy, I − γJ, LU and solves. These
// are SUNDIALS' documented custom implementations (an empty object from
// SUNMatNewEmpty / SUNLinSolNewEmpty given content and ops) running the same
// algorithm at a fixed size, ~8× fewer instructions.
constexpr int kN = state::kPlantSize;  // order of the Newton systems

Eigen::Map<Vector12d> Entries(N_Vector v) { return Eigen::Map<Vector12d>(NV_DATA_S(v)); }

// LU with partial pivoting done column by column as SUNDIALS' denseGETRF and
// denseGETRS do it: the largest |entry| of the column as pivot (the first on
// ties), whole-row interchanges, multipliers scaled by the reciprocal of the
// pivot, then the same substitutions. Same operations in the same order, so
// the same rounding.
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
  // multiply-adds, a few kB of code): it runs ~10 times a sample, and the
  // loops of a dozen entries otherwise cost twice the instructions in
  // bookkeeping.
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
  Matrix12d lu_;  // L below the diagonal (unit diagonal implied), U on and above
  std::array<int, kN> pivot_;  // row interchanged with row k at step k
};

NewtonLu& NewtonLuOf(SUNLinearSolver ls) { return *static_cast<NewtonLu*>(ls->content); }

}  // namespace

Matrix12d& NewtonMatrixOf(SUNMatrix a) { return *static_cast<Matrix12d*>(a->content); }

// The 12×12 matrix; CVODE clones it for its saved copy of J.
SUNMatrix NewNewtonMatrix(SUNContext ctx) {
  SUNMatrix a = SUNMatNewEmpty(ctx);
  if (a == nullptr) return nullptr;
  a->ops->getid = [](SUNMatrix) { return SUNMATRIX_CUSTOM; };
  a->ops->clone = [](SUNMatrix b) { return NewNewtonMatrix(b->sunctx); };
  a->ops->destroy = [](SUNMatrix b) {
    delete static_cast<Matrix12d*>(b->content);
    b->content = nullptr;
    SUNMatFreeEmpty(b);
  };
  a->ops->zero = [](SUNMatrix b) {
    NewtonMatrixOf(b).setZero();
    return SUNMAT_SUCCESS;
  };
  a->ops->copy = [](SUNMatrix from, SUNMatrix to) {
    NewtonMatrixOf(to) = NewtonMatrixOf(from);
    return SUNMAT_SUCCESS;
  };
  a->ops->scaleaddi = [](sunrealtype c, SUNMatrix b) {  // b ← c·b + I
    Matrix12d& m = NewtonMatrixOf(b);
    m *= c;
    m.diagonal().array() += 1.0;
    return SUNMAT_SUCCESS;
  };
  a->content = new (std::nothrow) Matrix12d(Matrix12d::Zero());
  if (a->content == nullptr) {
    SUNMatFreeEmpty(a);
    return nullptr;
  }
  return a;
}

// The direct solver of the Newton matrix above.
SUNLinearSolver NewNewtonSolver(SUNContext ctx) {
  SUNLinearSolver ls = SUNLinSolNewEmpty(ctx);
  if (ls == nullptr) return nullptr;
  ls->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  ls->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  ls->ops->initialize = [](SUNLinearSolver) { return SUNLS_SUCCESS; };
  // A zero pivot (I − γJ singular at this γ) is a recoverable failure, so
  // that CVODE retries with another step, as with SUNDIALS' dense solver.
  ls->ops->setup = [](SUNLinearSolver s, SUNMatrix a) {
    return NewtonLuOf(s).Factor(NewtonMatrixOf(a)) ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
  };
  ls->ops->solve = [](SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
    Entries(x) = Entries(b);
    NewtonLuOf(s).Solve(NV_DATA_S(x));
    return SUNLS_SUCCESS;
  };
  ls->ops->free = [](SUNLinearSolver s) {
    delete static_cast<NewtonLu*>(s->content);
    s->content = nullptr;
    SUNLinSolFreeEmpty(s);
    return SUNLS_SUCCESS;
  };
  ls->content = new (std::nothrow) NewtonLu();
  if (ls->content == nullptr) {
    SUNLinSolFreeEmpty(ls);
    return nullptr;
  }
  return ls;
}

}  // namespace cvode_detail
}  // namespace stewart
