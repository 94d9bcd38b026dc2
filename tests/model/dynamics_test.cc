#include "stewart/model/dynamics.h"

#include <cmath>
#include <random>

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
  EXPECT_TRUE(
      MatrixNear(d1.segment<3>(state::kAngularVelocity) - d0.segment<3>(state::kAngularVelocity),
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
  const Vector12d d =
      CalcStateDerivative(model, chi, Vector6d::Zero(), Vector3d::Zero(), Vector3d::Zero());
  // dL/dt = 0 in W for torque-free motion: L = I'ω, L̇ = I'ω̇ + ω × I'ω = 0.
  const Matrix3d R = CalcRotation<double>(chi.segment<3>(state::kAngle));
  const Matrix3d I_W = R * model.I_P() * R.transpose();
  const Vector3d w = chi.segment<3>(state::kAngularVelocity);
  const Vector3d L_dot = I_W * d.segment<3>(state::kAngularVelocity) + w.cross(I_W * w);
  EXPECT_TRUE(MatrixNear(L_dot, Vector3d::Zero(), kTol));
}

// A random state far from home: θx, θz anywhere, θy up to ±83° (cos θy ≥
// 0.12), fast spins and velocities; a random input, force and point.
struct RandomRhsPoint {
  Vector12d chi;
  Vector6d u;
  Vector3d f, r;
};

RandomRhsPoint DrawRhsPoint(const PlatformModel& model, std::mt19937& gen) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  RandomRhsPoint p;
  p.chi.segment<3>(state::kPosition) =
      model.home().head<3>() + 0.3 * Vector3d::NullaryExpr([&] { return unit(gen); });
  p.chi.segment<3>(state::kAngle) << M_PI * unit(gen), 1.45 * unit(gen), M_PI * unit(gen);
  p.chi.segment<3>(state::kVelocity) = 2 * Vector3d::NullaryExpr([&] { return unit(gen); });
  p.chi.segment<3>(state::kAngularVelocity) = 5 * Vector3d::NullaryExpr([&] { return unit(gen); });
  p.u = 30 * Vector6d::NullaryExpr([&] { return unit(gen); });
  p.f = 20 * Vector3d::NullaryExpr([&] { return unit(gen); });
  p.r = 0.5 * Vector3d::NullaryExpr([&] { return unit(gen); });
  return p;
}

// The double overload (dynamics.cc: R and θ̇ from one set of sines, the wrench
// without B, Euler's equation in P) against the template, the reference, at
// random states. Each block agrees to rounding relative to the size of the
// terms it sums: |ω|/cos θy for θ̇, (Σ|u_i| + |f| + m g)/m for v̇, and
// |I⁻¹| (Σ|u_i| ρ + |r||f| + |I| |ω|²) for ω̇ (ρ the platform radius, which
// bounds |R p_i × s_i|); a few ulps of each, so 1e-14.
TEST(Dynamics, DoubleOverloadMatchesTemplateAtRandomStates) {
  constexpr double kRelative = 1e-14;
  PlatformParameters params;
  params.inertia = {0.2, 0.3, 0.4};  // three different axes
  for (const PlatformModel& model : {PlatformModel(), PlatformModel(params)}) {
    std::mt19937 gen(16);
    const double rho = model.parameters().platform_radius;
    const double I_max = model.I_P().diagonal().maxCoeff();
    const double I_inv_max = model.I_P_inv().diagonal().maxCoeff();
    for (int n = 0; n < 2000; ++n) {
      const RandomRhsPoint p = DrawRhsPoint(model, gen);
      const Vector12d fast = CalcStateDerivative(model, p.chi, p.u, p.f, p.r);
      const Vector12d ref = CalcStateDerivative<double>(model, p.chi, p.u, p.f, p.r);
      const double w2 = p.chi.segment<3>(state::kAngularVelocity).squaredNorm();
      const double u1 = p.u.cwiseAbs().sum();
      const double scale_angle = std::sqrt(w2) / std::abs(std::cos(p.chi(state::kAngle + 1)));
      const double scale_v = (u1 + p.f.norm() + model.mass() * model.gravity()) / model.mass();
      const double scale_w = I_inv_max * (u1 * rho + p.r.norm() * p.f.norm() + I_max * w2);
      const Vector12d d = (fast - ref).cwiseAbs();
      EXPECT_EQ(fast.segment<3>(state::kPosition), ref.segment<3>(state::kPosition));
      EXPECT_LE(d.segment<3>(state::kAngle).maxCoeff(), kRelative * scale_angle) << n;
      EXPECT_LE(d.segment<3>(state::kVelocity).maxCoeff(), kRelative * scale_v) << n;
      EXPECT_LE(d.segment<3>(state::kAngularVelocity).maxCoeff(), kRelative * scale_w) << n;
    }
  }
}

}  // namespace
}  // namespace stewart
