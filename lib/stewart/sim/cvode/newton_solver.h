// The Newton systems (I − γJ) x = b of BDF, solved directly on the 12×12
// matrix. SUNDIALS' dense SUNMatrix and SUNLinSol_Dense, built without
// optimisation and written for any n, would spend nearly half of a 1 ms
// sample on the J copy, I − γJ, LU and solves. These are SUNDIALS'
// documented custom implementations (an empty object from SUNMatNewEmpty /
// SUNLinSolNewEmpty given content and ops) running the same algorithm at a
// fixed size (newton_lu.h), for a fraction of that (doc/benchmarks.md,
// "Measurements behind design choices").
#pragma once

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "stewart/model/types.h"

namespace stewart::cvode {

/// A new 12×12 matrix (zero) for CVODE's Jacobian and Newton matrix; CVODE
/// clones it for its saved copy of J. Null when out of memory.
SUNMatrix NewNewtonMatrix(SUNContext ctx);

/// The entries of a matrix made by NewNewtonMatrix.
inline Matrix12d& NewtonMatrixOf(SUNMatrix a) { return *static_cast<Matrix12d*>(a->content); }

/// A direct solver (LU with partial pivoting) of the matrices made by
/// NewNewtonMatrix. Null when out of memory.
SUNLinearSolver NewNewtonSolver(SUNContext ctx);

}  // namespace stewart::cvode
