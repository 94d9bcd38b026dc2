#include "stewart/model/dynamics.h"

namespace stewart {

Vector12d CalcStateDerivative(const PlatformModel& model, const Vector12d& chi, const Vector6d& u,
                              const Vector3d& f, const Vector3d& r) {
  return CalcStateDerivative<double>(model, chi, u, f, r);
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
