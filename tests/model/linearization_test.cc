#include "stewart/model/linearization.h"

#include <gtest/gtest.h>

#include "eigen_matrix_compare.h"
#include "stewart/model/dynamics.h"
#include "stewart/model/kinematics.h"

namespace stewart {
namespace {

using test::Compare;
using test::MatrixNear;

// Central differences with h = 1e-6: truncation O(h²·|χ̇'''|) ≈ 1e-11 and
// rounding O(eps·|χ̇|/h) ≈ 1e-9 for |χ̇| ~ 10 (the hover forces are ~ 3 N);
// the relative 1e-6 bound leaves three orders of margin.
constexpr double kFdStep = 1e-6;
constexpr double kFdTol = 1e-6;
// m g ≈ 15 N is balanced by six leg forces: the residual acceleration is
// rounding of sums of O(10) terms, a few eps·10 ≈ 1e-14.
constexpr double kEquilibriumTol = 1e-12;
// Same products evaluated in a different order (AutoDiff vs diag·B): a few ulps.
constexpr double kRoundingTol = 1e-14;

TEST(ControlLinearization, OperatingPointIsHoverEquilibrium) {
  const PlatformModel model;
  const OperatingPoint op = CalcOperatingPoint(model);
  Vector12d chi0_expected = Vector12d::Zero();
  chi0_expected.head<6>() = model.home();
  EXPECT_TRUE(MatrixNear(op.chi0, chi0_expected, 0.0));
  EXPECT_TRUE(MatrixNear(op.u0, CalcHoverForces(model, model.home()), 0.0));
  // Home is (0, 0, 1) m at θ = 0 for the reference platform.
  EXPECT_EQ(op.chi0(state::kPosition + 2), 1.0);
  const Vector12d chi_dot =
      CalcStateDerivative(model, op.chi0, op.u0, Vector3d::Zero(), Vector3d::Zero());
  EXPECT_TRUE(MatrixNear(chi_dot, Vector12d::Zero(), kEquilibriumTol));
}

TEST(ControlLinearization, JacobiansMatchFiniteDifferences) {
  const PlatformModel model;
  const OperatingPoint op = CalcOperatingPoint(model);
  const PlantJacobians jac = LinearizeAtOperatingPoint(model);
  const Vector3d zero = Vector3d::Zero();
  Matrix12d A_fd;
  for (int k = 0; k < 12; ++k) {
    const Vector12d d = Vector12d::Unit(k) * kFdStep;
    A_fd.col(k) = (CalcStateDerivative(model, op.chi0 + d, op.u0, zero, zero) -
                   CalcStateDerivative(model, op.chi0 - d, op.u0, zero, zero)) /
                  (2 * kFdStep);
  }
  Matrix12x6d D_fd;
  for (int k = 0; k < 6; ++k) {
    const Vector6d d = Vector6d::Unit(k) * kFdStep;
    D_fd.col(k) = (CalcStateDerivative(model, op.chi0, op.u0 + d, zero, zero) -
                   CalcStateDerivative(model, op.chi0, op.u0 - d, zero, zero)) /
                  (2 * kFdStep);
  }
  EXPECT_TRUE(MatrixNear(jac.A, A_fd, kFdTol, Compare::kRelative));
  EXPECT_TRUE(MatrixNear(jac.D, D_fd, kFdTol, Compare::kRelative));
}

TEST(ControlLinearization, JacobiansHaveTheRigidBodyStructure) {
  const PlatformModel model;
  const PlantJacobians jac = LinearizeAtOperatingPoint(model);
  // q̇ rows: ṫ = v and θ̇ = E(0)⁻¹ ω = ω exactly; no input enters them.
  Mat<double, 6, 12> q_rows_expected = Mat<double, 6, 12>::Zero();
  q_rows_expected.rightCols<6>().setIdentity();
  EXPECT_TRUE(MatrixNear(jac.A.topRows<6>(), q_rows_expected, 0.0));
  EXPECT_TRUE(MatrixNear(jac.D.topRows<6>(), Matrix6d::Zero(), 0.0));
  // At rest nothing depends on the velocities (ω × Iω is quadratic).
  EXPECT_TRUE(MatrixNear(jac.A.bottomRightCorner<6, 6>(), Matrix6d::Zero(), 0.0));
  // Acceleration rows of D: diag(1/m, I⁻¹) B(q₀), with I' = I at θ = 0.
  Matrix6d M_inv = Matrix6d::Zero();
  M_inv.topLeftCorner<3, 3>() = Matrix3d::Identity() / model.mass();
  M_inv.bottomRightCorner<3, 3>() = model.I_P_inv();
  EXPECT_TRUE(MatrixNear(jac.D.bottomRows<6>(), M_inv * CalcInputMatrix(model, model.home()),
                         kRoundingTol, Compare::kRelative));
}

}  // namespace
}  // namespace stewart
