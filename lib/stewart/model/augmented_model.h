// The 18-state model the filter estimates (doc/model.md "Extended Kalman filter",
// paper eqs 29–37): x = [q; q̇; f; r] with ḟ = 0, ṙ = 0, and the measurement
// y = [l₁ … l₆; r]. Also the exact Jacobians of the plant dynamics: in closed
// form for the state (the filter and the integrator need them every sample),
// and by forward-mode automatic differentiation of CalcStateDerivative for the
// input (the controller design needs it once).
#pragma once

#include "stewart/model/dynamics.h"

namespace stewart {

using Matrix12x6d = Mat<double, 12, 6>;
using Matrix12x18d = Mat<double, 12, 18>;
using Matrix9x18d = Mat<double, 9, 18>;

/// ẋ = [χ̇(χ, u, f, r); 0; 0] (18) for x = [χ; f; r].
Vector18d CalcAugmentedStateDerivative(const PlatformModel& model, const Vector18d& x,
                                       const Vector6d& u);

/// ∂χ̇/∂x (12×18) at (χ, u, f, r) for x = [χ; f; r]: the top 12 rows of A
/// below, exact and in closed form (the derivation is in augmented_model.cc).
/// Its left 12×12 block is ∂χ̇/∂χ; equal to CalcPlantJacobians(...).A up to
/// rounding, at about a tenth of the cost of the AutoDiff evaluation.
Matrix12x18d CalcStateDerivativeJacobian(const PlatformModel& model, const Vector12d& chi,
                                         const Vector6d& u, const Vector3d& f, const Vector3d& r);

/// A = ∂ẋ/∂x (18×18) at (x, u), exact: [CalcStateDerivativeJacobian; 0]
/// (replaces the paper's eqs 32–35, see doc/model.md errata 4–5 for the
/// corrected signs).
Matrix18d CalcAugmentedStateJacobian(const PlatformModel& model, const Vector18d& x,
                                     const Vector6d& u);

/// ẋ = CalcAugmentedStateDerivative and A = CalcAugmentedStateJacobian together.
void CalcAugmentedStateDerivativeAndJacobian(const PlatformModel& model, const Vector18d& x,
                                             const Vector6d& u, Vector18d* x_dot, Matrix18d* A);

/// y = h(x) = [l(q); r] (9): leg lengths (m) and the force point (m, W).
Vector9d CalcMeasurement(const PlatformModel& model, const Vector18d& x);

/// H = ∂h/∂x (9×18): [J_l_q 0 0 0; 0 0 0 I₃] (paper eq 37 with erratum 7).
Matrix9x18d CalcMeasurementJacobian(const PlatformModel& model, const Vector18d& x);

/// Jacobians of the plant dynamics χ̇ = f(χ, u, f, r) at a point.
struct PlantJacobians {
  Matrix12d A;     // ∂χ̇/∂χ
  Matrix12x6d D;   // ∂χ̇/∂u
};

/// ∂χ̇/∂χ and ∂χ̇/∂u at (χ, u, f, r), exact (automatic differentiation; an
/// independent evaluation of the closed form of CalcStateDerivativeJacobian).
PlantJacobians CalcPlantJacobians(const PlatformModel& model, const Vector12d& chi,
                                  const Vector6d& u, const Vector3d& f, const Vector3d& r);

}  // namespace stewart
