// The operating point of the linear controller and the plant linearised
// there, the starting point of the pole placement of paper eqs 22–28
// (doc/model.md "Controller"): the platform at rest at its home pose, held by the
// hover leg forces, with no external load.
#pragma once

#include "stewart/model/augmented_model.h"
#include "stewart/model/platform_model.h"
#include "stewart/model/types.h"

namespace stewart {

/// (χ₀, u₀): the equilibrium the controller regulates about (doc/model.md
/// "Controller", M2).
struct OperatingPoint {
  Vector12d chi0;  // [q₀; 0]: home pose (m, rad), at rest (m/s, rad/s)
  Vector6d u0;     // hover leg forces B(q₀)⁻¹ [0, 0, m g, 0, 0, 0] (N)
};

/// χ₀ = [model.home(); 0] (12) and u₀ = CalcHoverForces(model, home) (6, N).
/// With f = 0 the plant is at equilibrium there: χ̇(χ₀, u₀, 0, 0) = 0.
/// Never throws for a validated model (B(q₀) is checked by the model).
OperatingPoint CalcOperatingPoint(const PlatformModel& model);

/// χ̇ ≈ A δχ + D δu (eq 21) at (χ₀, u₀) with f = 0, r = 0, the pair that
/// paper eqs 22–28 place the poles of: A (12×12) = J_chidot_chi = ∂χ̇/∂χ,
/// D (12×6) = J_chidot_u = ∂χ̇/∂u (1/kg, 1/(kg·m²) rows), exact (automatic
/// differentiation, CalcAutoDiffJ_chidot_chi_u). At θ = 0, E(θ) = I, so the
/// angle rows of A are [0 0 0 I] exactly. Never throws for a validated model.
PlantJacobians LinearizeAtOperatingPoint(const PlatformModel& model);

}  // namespace stewart
