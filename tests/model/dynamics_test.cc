#include "stewart/model/dynamics.h"

#include <gtest/gtest.h>

#include "eigen_matrix_compare.h"

namespace stewart {
namespace {

using test::MatrixNear;

// Hover forces solve a 6×6 system of cond ~10: residual accelerations are
// rounding, ~1e-15 relative to g.
constexpr double kTol = 1e-12;

Vector12d HomeAtRest(const PlatformModel& model) {
  Vector12d chi = Vector12d::Zero();
  chi.head<6>() = model.home();
  return chi;
}

TEST(Dynamics, HoverForcesGiveZeroAcceleration) {
  const PlatformModel model;
  const Vector6d u0 = CalcHoverForces(model, model.home());
  const Vector12d chi_dot =
      CalcStateDerivative(model, HomeAtRest(model), u0, Vector3d::Zero(), Vector3d::Zero());
  EXPECT_TRUE(MatrixNear(chi_dot, Vector12d::Zero(), kTol));
  // Each leg pushes: with the legs splayed symmetrically all six carry load.
  EXPECT_GT(u0.minCoeff(), 0);
}

TEST(Dynamics, ExternalForceGivesNewtonEulerAcceleration) {
  const PlatformModel model;
  const Vector6d u0 = CalcHoverForces(model, model.home());
  const Vector3d f(1, -0.5, 7), r(0.1, 0, 0);
  const Vector12d chi_dot = CalcStateDerivative(model, HomeAtRest(model), u0, f, r);
  EXPECT_TRUE(MatrixNear(chi_dot.segment<3>(state::kVelocity), f / model.mass(), kTol));
  const Vector3d alpha = model.I_P().inverse() * r.cross(f);  // I' = I at θ = 0
  EXPECT_TRUE(MatrixNear(chi_dot.segment<3>(state::kAngularVelocity), alpha, kTol));
  // Away from home the inertia turns with the platform: I' = R I Rᵀ.
  Vector12d chi = HomeAtRest(model);
  chi.segment<3>(state::kAngle) = Vector3d(0.2, -0.1, 0.3);
  const Matrix3d R = CalcRotation<double>(chi.segment<3>(state::kAngle));
  const Vector12d d0 = CalcStateDerivative(model, chi, Vector6d::Zero(), Vector3d::Zero(), r);
  const Vector12d d1 = CalcStateDerivative(model, chi, Vector6d::Zero(), f, r);
  EXPECT_TRUE(MatrixNear(d1.segment<3>(state::kAngularVelocity) -
                             d0.segment<3>(state::kAngularVelocity),
                         R * model.I_P().inverse() * R.transpose() * r.cross(f), kTol));
}

TEST(Dynamics, GyroscopicTermConservesEnergyRateAtZeroInput) {
  // With no gravity, input or force, d/dt(½ ωᵀI'ω) = ωᵀ(I'ω̇ + ½ İ'ω) = 0.
  PlatformParameters p;
  p.gravity = 0;
  p.inertia = {0.2, 0.3, 0.4};
  const PlatformModel model(p);
  Vector12d chi = HomeAtRest(model);
  chi.segment<3>(state::kAngle) = Vector3d(0.3, 0.2, -0.4);
  chi.segment<3>(state::kAngularVelocity) = Vector3d(1.0, -2.0, 0.5);
  const Vector12d d = CalcStateDerivative(model, chi, Vector6d::Zero(), Vector3d::Zero(),
                                          Vector3d::Zero());
  // dL/dt = 0 in W for torque-free motion: L = I'ω, L̇ = I'ω̇ + ω × I'ω = 0.
  const Matrix3d R = CalcRotation<double>(chi.segment<3>(state::kAngle));
  const Matrix3d I_W = R * model.I_P() * R.transpose();
  const Vector3d w = chi.segment<3>(state::kAngularVelocity);
  const Vector3d L_dot = I_W * d.segment<3>(state::kAngularVelocity) + w.cross(I_W * w);
  EXPECT_TRUE(MatrixNear(L_dot, Vector3d::Zero(), kTol));
}

}  // namespace
}  // namespace stewart
