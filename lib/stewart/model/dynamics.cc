#include "stewart/model/dynamics.h"

namespace stewart {

// The template's equations with fewer operations (the results agree to
// rounding, tests/model/dynamics_test.cc): the cosines and sines of θ computed
// once for R and θ̇ (3 sincos, not 5); the leg wrench from the legs alone
// (CalcLegWrench, not B u); and Euler's equation in P, where I is constant:
// with ω_P = Rᵀ ω and h_P = I ω_P, ω × (I' ω) = R (ω_P × h_P), so
// ω̇ = R I⁻¹ (Rᵀ (M + r × f) − ω_P × h_P): three matrix-vector products by R
// instead of the two 3×3×3 products I' = R I Rᵀ, I'⁻¹ = R I⁻¹ Rᵀ, and I, I⁻¹
// applied as diagonals (platform_model.h). It costs about half the template
// in double (doc/benchmarks.md, "Measurements behind design choices").
// -fno-math-errno would not help: GCC already merges each cos, sin pair into
// one sincos, and the leg lengths' square roots are SSE2 sqrtpd, which never
// set errno.
Vector12d CalcStateDerivative(const PlatformModel& model, const Vector12d& chi, const Vector6d& u,
                              const Vector3d& f, const Vector3d& r) {
  using namespace state;
  const Vector3d w = chi.segment<3>(kAngularVelocity);
  const AngleCosSin<double> c = CalcAngleCosSin<double>(chi.segment<3>(kAngle));
  const Matrix3d R_WP = CalcRotation(c);
  const Vector6d wrench = CalcLegWrench(CalcLegRows(model, R_WP, chi.segment<3>(kPosition)), u);
  const Vector3d w_P = R_WP.transpose() * w;
  const Vector3d h_P = model.I_P().diagonal().cwiseProduct(w_P);  // I diagonal in P
  const Vector3d moment_P = R_WP.transpose() * (wrench.tail<3>() + r.cross(f)) - w_P.cross(h_P);

  Vector3d force = wrench.head<3>() + f;
  force(2) -= model.mass() * model.gravity();
  Vector12d chi_dot;
  chi_dot.segment<3>(kPosition) = chi.segment<3>(kVelocity);
  chi_dot.segment<3>(kAngle) = CalcAngleRates(c, w);
  chi_dot.segment<3>(kVelocity) = force / model.mass();
  chi_dot.segment<3>(kAngularVelocity) = R_WP * model.I_P_inv().diagonal().cwiseProduct(moment_P);
  return chi_dot;
}

Vector6d CalcHoverForces(const PlatformModel& model, const Vector6d& q0) {
  Vector6d wrench = Vector6d::Zero();
  wrench(2) = model.mass() * model.gravity();
  return CalcInputMatrix(model, q0).fullPivLu().solve(wrench);
}

double CalcKineticEnergy(const PlatformModel& model, const Vector12d& chi) {
  const Vector3d v = chi.segment<3>(state::kVelocity);
  const Vector3d w = chi.segment<3>(state::kAngularVelocity);
  return 0.5 * model.mass() * v.squaredNorm() + 0.5 * w.dot(CalcAngularMomentum(model, chi));
}

Vector3d CalcAngularMomentum(const PlatformModel& model, const Vector12d& chi) {
  const Matrix3d R = CalcRotation<double>(chi.segment<3>(state::kAngle));
  return R * model.I_P() * R.transpose() * chi.segment<3>(state::kAngularVelocity);
}

}  // namespace stewart
