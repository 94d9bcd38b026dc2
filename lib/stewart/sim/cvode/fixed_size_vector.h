// CVODE's vector arithmetic on the 12 entries of χ with fixed-size Eigen
// expressions. The SUNDIALS of Debian 12 is built without optimisation: its
// serial vector operations spill every value to the stack, and with the
// Jacobian and the linear algebra fast (newton_solver.h) they would be a
// large share of a BDF sample (doc/benchmarks.md, "Measurements behind
// design choices"). The overrides compute the same thing entry by entry
// (the norms may sum in another order, a change at the ulp level). CVODE
// clones all its work vectors, ops table included, from the state vector
// given to CVodeInit, so every vector of the plant's integrator has
// kPlantSize entries and these ops.
#pragma once

#include <nvector/nvector_serial.h>
#include <Eigen/Core>

#include "stewart/model/types.h"

namespace stewart::cvode {

/// The entries of a serial N_Vector of kPlantSize entries.
inline Eigen::Map<Vector12d> Entries(N_Vector v) { return Eigen::Map<Vector12d>(NV_DATA_S(v)); }

/// Replaces the ops of `v` (a serial N_Vector of kPlantSize entries) that
/// CVODE calls by fixed-size ones; call it before CVodeInit clones `v`.
void UseFixedSizeVectorOps(N_Vector v);

}  // namespace stewart::cvode
