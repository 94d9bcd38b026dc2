// The 18-state model the filter estimates (doc/model.md "Extended Kalman filter",
// paper eqs 29–37): x = [q; q̇; f; r] with ḟ = 0, ṙ = 0, and the measurement
// y = [l₁ … l₆; r]. Also the exact Jacobians of the plant dynamics χ̇ (eq 16),
// named J_out_in (the derivative of out by in):
//   CalcClosedFormJ_chidot_x   ∂χ̇/∂x (12×18), closed form: the filter, the
//                              integrator's Newton solves (every sample);
//   CalcClosedFormJ_xdot_x     ∂ẋ/∂x (18×18) = [∂χ̇/∂x; 0], closed form: the
//                              filter's A (eqs 32–36) and the observability test;
//   CalcAutoDiffJ_chidot_chi_u ∂χ̇/∂χ and ∂χ̇/∂u, by forward-mode automatic
//                              differentiation of CalcStateDerivative: the
//                              controller's linearisation (eqs 19–21), once.
#pragma once

#include "stewart/model/dynamics.h"

namespace stewart {

using Matrix12x6d = Mat<double, 12, 6>;
using Matrix12x18d = Mat<double, 12, 18>;
using Matrix9x18d = Mat<double, 9, 18>;

/// ẋ = [χ̇(χ, u, f, r); 0; 0] (18) for x = [χ; f; r] (eqs 29–31).
Vector18d CalcAugmentedStateDerivative(const PlatformModel& model, const Vector18d& x,
                                       const Vector6d& u);

/// J_chidot_x = ∂χ̇/∂x (12×18) at (χ, u, f, r) for x = [χ; f; r]: exact and
/// in closed form (the derivation is in augmented_model.cc; eqs 32–36 with
/// doc/model.md errata 4–5). Its left 12×12 block is ∂χ̇/∂χ, equal to the
/// AutoDiff CalcAutoDiffJ_chidot_chi_u(...).A up to rounding at about a tenth
/// of its cost.
Matrix12x18d CalcClosedFormJ_chidot_x(const PlatformModel& model, const Vector12d& chi,
                                      const Vector6d& u, const Vector3d& f, const Vector3d& r);

/// J_xdot_x = A = ∂ẋ/∂x (18×18) at (x, u), exact: [CalcClosedFormJ_chidot_x; 0]
/// (ḟ = ṙ = 0). Replaces the paper's eqs 32–35, see doc/model.md errata 4–5
/// for the corrected signs.
Matrix18d CalcClosedFormJ_xdot_x(const PlatformModel& model, const Vector18d& x, const Vector6d& u);

/// y = h(x) = [l(q); r] (9): leg lengths (m) and the force point (m, W) (eq 18).
Vector9d CalcMeasurement(const PlatformModel& model, const Vector18d& x);

/// H = ∂h/∂x (9×18): [J_l_q 0 0 0; 0 0 0 I₃] (paper eq 37 with erratum 7).
Matrix9x18d CalcMeasurementJacobian(const PlatformModel& model, const Vector18d& x);

/// CalcMeasurement, and CalcMeasurementJacobian into *H, from one evaluation
/// of the legs (CalcLegLengthsAndJacobian): the same values, bit for bit.
Vector9d CalcMeasurementAndJacobian(const PlatformModel& model, const Vector18d& x, Matrix9x18d* H);

/// Jacobians of the plant dynamics χ̇ = f(χ, u, f, r) at a point, named A and
/// D as in the paper's linearisation χ̇ ≈ A δχ + D δu (eq 21).
struct PlantJacobians {
  Matrix12d A;    // J_chidot_chi = ∂χ̇/∂χ
  Matrix12x6d D;  // J_chidot_u = ∂χ̇/∂u
};

/// ∂χ̇/∂χ and ∂χ̇/∂u at (χ, u, f, r), exact, by automatic differentiation of
/// CalcStateDerivative (eq 16) in 18 directions: an evaluation independent of
/// the closed form of CalcClosedFormJ_chidot_x.
PlantJacobians CalcAutoDiffJ_chidot_chi_u(const PlatformModel& model, const Vector12d& chi,
                                          const Vector6d& u, const Vector3d& f, const Vector3d& r);

}  // namespace stewart
