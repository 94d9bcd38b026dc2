// The reference feedforward (doc/model.md "Force profiles, initial state,
// reference trajectories"): the leg forces, beyond the hover forces u₀, that
// the model needs to follow a reference motion exactly.
#pragma once

#include "stewart/model/platform_model.h"
#include "stewart/model/types.h"

namespace stewart {

/// u_ref = B(q_ref)⁻¹ w_ref − u₀ with
/// w_ref = [m ẗ_ref + m g e_z; I' ω̇_ref + ω_ref × I' ω_ref], I' = R I Rᵀ at
/// θ_ref: the inverse of the dynamics of model/dynamics.h with no external
/// load. `twist` = [ṫ; ω], `acceleration` = [ẗ; ω̇]. Throws
/// std::runtime_error if B(q_ref) is singular.
Vector6d CalcReferenceFeedforward(const PlatformModel& model, const Vector6d& u0,
                                  const Vector6d& q_ref, const Vector6d& twist,
                                  const Vector6d& acceleration);

}  // namespace stewart
