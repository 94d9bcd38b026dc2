// The Newton iteration's linear algebra for CVODE's BDF: I − γJ held as a
// fixed-size Eigen matrix (a SUNMatrix) and factored by an LU that repeats
// SUNDIALS' dense GETRF/GETRS operation for operation (a SUNLinearSolver).
// Internal to sim/cvode/.
#pragma once

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "stewart/model/types.h"

namespace stewart {
namespace cvode_detail {

/// The 12×12 matrix inside a SUNMatrix made by NewNewtonMatrix.
Matrix12d& NewtonMatrixOf(SUNMatrix a);

/// A SUNMatrix holding a Matrix12d; null on allocation failure.
SUNMatrix NewNewtonMatrix(SUNContext ctx);

/// A direct SUNLinearSolver on NewNewtonMatrix's matrices; null on failure.
SUNLinearSolver NewNewtonSolver(SUNContext ctx);

}  // namespace cvode_detail
}  // namespace stewart
