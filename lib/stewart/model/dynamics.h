// Rigid-body dynamics of the platform (paper eqs 7–16 with doc/model.md's errata):
//   m ẗ = B_s u + f − m g_c e_z
//   I' ω̇ + ω × (I' ω) = B_M u + r × f,   I' = R I Rᵀ
//   θ̇ = E(θ)⁻¹ ω
// The template on the scalar is the reference implementation: evaluated in
// Eigen's AutoDiff scalar for the controller's linearisation A, D (eqs 19–21,
// CalcAutoDiffJ_chidot_chi_u) and the tests' independent Jacobians. In double,
// the plant, the filter and the sensors call the non-template overload
// (dynamics.cc): the same equations with fewer operations, equal to the
// template to rounding (tests/model/dynamics_test.cc).
#pragma once

#include "stewart/model/kinematics.h"

namespace stewart {

/// χ̇ = f(χ, u, f, r) (12, eq 16): χ = [t; θ; ṫ; ω]; u leg forces (N); f
/// external force (N, W); r point of application from the platform origin
/// (m, W axes).
template <typename T>
Vec<T, 12> CalcStateDerivative(const PlatformModel& model, const Vec<T, 12>& chi,
                               const Vec<T, 6>& u, const Vec<T, 3>& f, const Vec<T, 3>& r) {
  using namespace state;
  const Vec<T, 6> q = chi.template segment<6>(kPose);
  const Vec<T, 3> theta = chi.template segment<3>(kAngle);
  const Vec<T, 3> v = chi.template segment<3>(kVelocity);
  const Vec<T, 3> w = chi.template segment<3>(kAngularVelocity);
  const LegGeometry<T> g = CalcLegGeometry<T>(model, q);
  const Vec<T, 6> wrench = g.B * u;

  Vec<T, 3> gravity_force = Vec<T, 3>::Zero();
  gravity_force(2) = T(model.mass() * model.gravity());
  const Mat<T, 3, 3> I_W = g.R_WP * model.I_P().template cast<T>() * g.R_WP.transpose();
  const Mat<T, 3, 3> I_W_inv = g.R_WP * model.I_P_inv().template cast<T>() * g.R_WP.transpose();
  const Vec<T, 3> moment = wrench.template tail<3>() + r.cross(f) - w.cross(I_W * w);

  Vec<T, 12> chi_dot;
  chi_dot.template segment<3>(kPosition) = v;
  chi_dot.template segment<3>(kAngle) = CalcAngleRates<T>(theta, w);
  chi_dot.template segment<3>(kVelocity) =
      (wrench.template head<3>() + f - gravity_force) / T(model.mass());
  chi_dot.template segment<3>(kAngularVelocity) = I_W_inv * moment;
  return chi_dot;
}

/// χ̇ for doubles, the fast path of the template (see dynamics.cc); what a
/// call with double arguments and no template argument resolves to.
Vector12d CalcStateDerivative(const PlatformModel& model, const Vector12d& chi, const Vector6d& u,
                              const Vector3d& f, const Vector3d& r);

/// u₀ = B(q₀)⁻¹ [0, 0, m g_c, 0, 0, 0]ᵀ: the leg forces that hold the platform
/// still at pose q0 against gravity alone (doc/model.md "Controller", M2).
Vector6d CalcHoverForces(const PlatformModel& model, const Vector6d& q0);

/// Kinetic energy ½ m |ṫ|² + ½ ωᵀ I' ω (J).
double CalcKineticEnergy(const PlatformModel& model, const Vector12d& chi);

/// Angular momentum about the centre of mass, I' ω, in W (kg·m²/s).
Vector3d CalcAngularMomentum(const PlatformModel& model, const Vector12d& chi);

}  // namespace stewart
