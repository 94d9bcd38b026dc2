// Ownership of the SUNDIALS objects of the plant (sim/cvode/cvode_plant.cc):
// each handle in a unique_ptr whose deleter calls SUNDIALS' own destructor,
// so that no path (an exception in the constructor included) leaks one.
#pragma once

#include <memory>
#include <string>
#include <type_traits>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

namespace stewart::cvode {

struct ContextDeleter {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix a) const { SUNMatDestroy(a); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver ls) const { SUNLinSolFree(ls); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver nls) const { SUNNonlinSolFree(nls); }
};
struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using NonlinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter>;
using CvodePtr = std::unique_ptr<void, CvodeDeleter>;

/// CVODE's name for a return flag ("CV_TOO_MUCH_WORK", ...; "UNKNOWN" if it
/// has none). The string CVODE returns is malloc'ed: call this on failure
/// only, never on the hot path.
std::string FlagName(int flag);

}  // namespace stewart::cvode
