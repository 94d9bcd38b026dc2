// The 18-state model of the filter (paper eqs 29–37): ẋ against Newton–Euler
// and the power of the forces computed here from the joint positions, and the
// three Jacobians against finite differences and against AutoDiff.
#include "stewart/model/augmented_model.h"

#include <array>
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <unsupported/Eigen/AutoDiff>

#include "eigen_matrix_compare.h"
#include "finite_difference.h"
#include "model/legs_by_hand.h"

namespace stewart {
namespace {

using test::CentralDifferenceJacobian;
using test::Compare;
using test::kCentralDifferenceStep;
using test::kCentralDifferenceTol;
using test::MatrixNear;

// Two exact evaluations of the same derivative in different orders (closed
// form against AutoDiff): rounding of sums of O(10) terms, with entries up to
// ~40 (∂ω̇/∂r = −I'⁻¹[f]× for |f_i| ≤ 10 N), a few eps each: measured worst
// 4.3e-15 relative to max(1, |entry|). 1e-12 leaves a margin of 200 and is
// six orders below the finite-difference bound, so only rounding passes.
constexpr double kExactTol = 1e-12;
// ẋ against the same physics written out here: rounding of the O(10)
// accelerations and moments, a few ulps (measured worst 2.4e-15 relative;
// the energy balance 7e-15 W of terms summing to ~30 W).
constexpr double kNewtonEulerTol = 1e-12;

Vector18d RandomFilterState(std::mt19937& gen, const PlatformModel& model) {
  std::uniform_real_distribution<double> u(-1, 1);
  Vector18d x;
  for (int k = 0; k < 18; ++k) x(k) = u(gen);
  x.head<3>() = model.home().head<3>() + 0.2 * x.head<3>();
  x.segment<3>(state::kAngle) *= 0.3;
  x.segment<3>(state::kForce) *= 10;
  x.segment<3>(state::kPoint) *= 0.4;
  return x;
}

Vector6d RandomLegForces(std::mt19937& gen) {
  std::uniform_real_distribution<double> uu(0, 10);
  Vector6d u;
  for (int k = 0; k < 6; ++k) u(k) = uu(gen);
  return u;
}

// ∂χ̇/∂x by forward-mode AutoDiff of CalcStateDerivative in the 18
// directions of x (u held): independent of the closed form, and wider than
// the library's CalcAutoDiffJ_chidot_chi_u (which leaves out f and r).
Matrix12x18d AutoDiffJ_chidot_x(const PlatformModel& model, const Vector18d& x, const Vector6d& u) {
  using T = Eigen::AutoDiffScalar<Vector18d>;
  Vec<T, 18> x_ad;
  for (int k = 0; k < 18; ++k) x_ad(k) = T(x(k), 18, k);
  const Vec<T, 12> chi_dot = CalcStateDerivative<T>(
      model, Vec<T, 12>(x_ad.head<12>()), Vec<T, 6>(u.cast<T>()),
      Vec<T, 3>(x_ad.segment<3>(state::kForce)), Vec<T, 3>(x_ad.segment<3>(state::kPoint)));
  Matrix12x18d J;
  for (int i = 0; i < 12; ++i) J.row(i) = chi_dot(i).derivatives().transpose();
  return J;
}

// A random state and leg forces with ẋ and what the physics checks need,
// computed here from the joints (model/legs_by_hand.h).
struct PhysicsSample {
  Vector18d x, x_dot;
  Vector6d u;
  Vector3d v, w, f, r;  // ṫ, ω, f, r
  Matrix3d I_W;         // I' = R I Rᵀ (eq 10)
  std::array<test::LegByHand, kLegs> legs;
};

PhysicsSample RandomPhysicsSample(std::mt19937& gen, const PlatformModel& model) {
  PhysicsSample s;
  s.x = RandomFilterState(gen, model);
  s.u = RandomLegForces(gen);
  s.x_dot = CalcAugmentedStateDerivative(model, s.x, s.u);
  s.v = s.x.segment<3>(state::kVelocity);
  s.w = s.x.segment<3>(state::kAngularVelocity);
  s.f = s.x.segment<3>(state::kForce);
  s.r = s.x.segment<3>(state::kPoint);
  const Matrix3d R = test::RotationByAngleAxis(s.x.segment<3>(state::kAngle));
  s.I_W = R * model.I_P() * R.transpose();
  s.legs = test::LegsByHand(model, s.x.head<6>());
  return s;
}

TEST(AugmentedModel, StateDerivativeSatisfiesNewtonEulerFromTheJoints) {
  // m v̇ = Σ u_i s_i + f − m g e_z and I'ω̇ + ω × I'ω = Σ u_i p_i × s_i + r × f
  // (eqs 11a, 11b), E(θ) θ̇ = ω (eq 2, corrected), ṫ = v, ḟ = ṙ = 0, with s_i,
  // p_i, R and E computed here from the joint positions and AngleAxis.
  const PlatformModel model;
  std::mt19937 gen(10);
  for (int n = 0; n < 20; ++n) {
    const PhysicsSample s = RandomPhysicsSample(gen, model);
    Vector3d force = s.f - model.mass() * model.gravity() * Vector3d::UnitZ();
    Vector3d moment = s.r.cross(s.f);
    for (int i = 0; i < kLegs; ++i) {
      force += s.u(i) * s.legs[i].s_W;
      moment += s.u(i) * s.legs[i].p_PoPi_W.cross(s.legs[i].s_W);
    }
    const Matrix3d E = test::AngularVelocityMapByAngleAxis(s.x.segment<3>(state::kAngle));
    const Vector3d w_dot = s.x_dot.segment<3>(state::kAngularVelocity);
    EXPECT_TRUE(MatrixNear(s.x_dot.segment<3>(state::kPosition), s.v, 0.0));
    EXPECT_TRUE(MatrixNear(E * s.x_dot.segment<3>(state::kAngle), s.w, kNewtonEulerTol,
                           Compare::kRelative));
    EXPECT_TRUE(MatrixNear(model.mass() * s.x_dot.segment<3>(state::kVelocity), force,
                           kNewtonEulerTol, Compare::kRelative));
    EXPECT_TRUE(MatrixNear(s.I_W * w_dot + s.w.cross(s.I_W * s.w), moment, kNewtonEulerTol,
                           Compare::kRelative));
    EXPECT_TRUE(MatrixNear(s.x_dot.tail<6>(), Vec<double, 6>::Zero(), 0.0));
  }
}

TEST(AugmentedModel, KineticEnergyRateIsThePowerOfTheForces) {
  // d/dt(½ m |v|² + ½ ωᵀI'ω) = m v·v̇ + ω·I'ω̇ (ωᵀ İ' ω = 0 for
  // İ' = [ω]×I' − I'[ω]×) must equal the power of the legs Σ u_i l̇_i, with
  // l̇_i = s_i·(v + ω × p_i), of f at its point, f·(v + ω × r), and of
  // gravity, −m g v_z: a conservation law the model must obey for any state.
  const PlatformModel model;
  std::mt19937 gen(14);
  for (int n = 0; n < 20; ++n) {
    const PhysicsSample s = RandomPhysicsSample(gen, model);
    const double energy_rate = model.mass() * s.v.dot(s.x_dot.segment<3>(state::kVelocity)) +
                               s.w.dot(s.I_W * s.x_dot.segment<3>(state::kAngularVelocity));
    double power = s.f.dot(s.v + s.w.cross(s.r)) - model.mass() * model.gravity() * s.v.z();
    double scale = std::abs(power);
    for (int i = 0; i < kLegs; ++i) {
      const double leg_power = s.u(i) * s.legs[i].s_W.dot(s.v + s.w.cross(s.legs[i].p_PoPi_W));
      power += leg_power;
      scale += std::abs(leg_power);
    }
    // Rounding of a sum of terms of size `scale` (~30 W): a few ulps each.
    EXPECT_NEAR(energy_rate, power, kNewtonEulerTol * scale) << "state " << n;
  }
}

TEST(AugmentedModel, ClosedFormJacobianMatchesFiniteDifferencesAndAutoDiff) {
  // The closed form (eqs 32–36 with errata 4–5) against two independent
  // references, over states the filter meets (tilted, spinning, loaded), not
  // only at the operating point: central differences of ẋ, and AutoDiff of
  // χ̇, to which it must be equal up to rounding (the equivalence that lets
  // the filter and the integrator use the closed form).
  const PlatformModel model;
  std::mt19937 gen(11);
  for (int n = 0; n < 20; ++n) {
    const Vector18d x = RandomFilterState(gen, model);
    const Vector6d u = RandomLegForces(gen);
    const Matrix18d J_xdot_x = CalcClosedFormJ_xdot_x(model, x, u);
    const Matrix18d J_fd = CentralDifferenceJacobian(
        [&](const Vector18d& xk) { return CalcAugmentedStateDerivative(model, xk, u); }, x,
        kCentralDifferenceStep);
    EXPECT_TRUE(MatrixNear(J_xdot_x, J_fd, kCentralDifferenceTol, Compare::kRelative));
    EXPECT_TRUE(MatrixNear(J_xdot_x.bottomRows<6>(), Mat<double, 6, 18>::Zero(), 0.0));

    const Vector3d f = x.segment<3>(state::kForce), r = x.segment<3>(state::kPoint);
    const Matrix12x18d J_chidot_x = CalcClosedFormJ_chidot_x(model, x.head<12>(), u, f, r);
    EXPECT_TRUE(MatrixNear(J_chidot_x, J_xdot_x.topRows<12>(), 0.0));
    EXPECT_TRUE(
        MatrixNear(J_chidot_x, AutoDiffJ_chidot_x(model, x, u), kExactTol, Compare::kRelative));
    // And the library's AutoDiff of the linearisation agrees on ∂χ̇/∂χ.
    const PlantJacobians J_ad = CalcAutoDiffJ_chidot_chi_u(model, x.head<12>(), u, f, r);
    EXPECT_TRUE(MatrixNear(J_chidot_x.leftCols<12>(), J_ad.A, kExactTol, Compare::kRelative));
  }
}

TEST(AugmentedModel, MeasurementIsLegLengthsAndPointWithFiniteDifferenceJacobian) {
  const PlatformModel model;
  std::mt19937 gen(12);
  for (int n = 0; n < 20; ++n) {
    const Vector18d x = RandomFilterState(gen, model);
    Vector9d y_expected;
    y_expected << test::LegLengthsByHand(model, x.head<6>()), x.segment<3>(state::kPoint);
    // Lengths ~1 m from the same sums in another order: a few ulps.
    EXPECT_TRUE(MatrixNear(CalcMeasurement(model, x), y_expected, 1e-15, Compare::kRelative));
    const Matrix9x18d H = CalcMeasurementJacobian(model, x);
    const Matrix9x18d H_fd = CentralDifferenceJacobian(
        [&](const Vector18d& xk) { return CalcMeasurement(model, xk); }, x, kCentralDifferenceStep);
    EXPECT_TRUE(MatrixNear(H, H_fd, kCentralDifferenceTol, Compare::kRelative));
  }
}

TEST(AugmentedModel, AutoDiffPlantJacobiansMatchFiniteDifferences) {
  const PlatformModel model;
  std::mt19937 gen(13);
  for (int n = 0; n < 20; ++n) {
    const Vector18d x = RandomFilterState(gen, model);
    const Vector12d chi = x.head<12>();
    const Vector3d f = x.segment<3>(state::kForce), r = x.segment<3>(state::kPoint);
    const Vector6d u = CalcHoverForces(model, model.home()) + Vector6d::Random();
    const PlantJacobians J = CalcAutoDiffJ_chidot_chi_u(model, chi, u, f, r);
    const Matrix12d J_chidot_chi_fd = CentralDifferenceJacobian(
        [&](const Vector12d& c) { return CalcStateDerivative(model, c, u, f, r); }, chi,
        kCentralDifferenceStep);
    const Matrix12x6d J_chidot_u_fd = CentralDifferenceJacobian(
        [&](const Vector6d& uk) { return CalcStateDerivative(model, chi, uk, f, r); }, u,
        kCentralDifferenceStep);
    EXPECT_TRUE(MatrixNear(J.A, J_chidot_chi_fd, kCentralDifferenceTol, Compare::kRelative));
    EXPECT_TRUE(MatrixNear(J.D, J_chidot_u_fd, kCentralDifferenceTol, Compare::kRelative));
  }
}

}  // namespace
}  // namespace stewart
