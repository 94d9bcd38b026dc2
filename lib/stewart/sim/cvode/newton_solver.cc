#include "stewart/sim/cvode/newton_solver.h"

#include <new>

#include <nvector/nvector_serial.h>

#include "stewart/sim/cvode/fixed_size_vector.h"
#include "stewart/sim/cvode/newton_lu.h"

namespace stewart::cvode {
namespace {

NewtonLu& NewtonLuOf(SUNLinearSolver ls) { return *static_cast<NewtonLu*>(ls->content); }

}  // namespace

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

}  // namespace stewart::cvode
