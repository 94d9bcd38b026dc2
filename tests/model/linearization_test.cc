#include "stewart/model/linearization.h"

#include <gtest/gtest.h>

#include "eigen_matrix_compare.h"
#include "finite_difference.h"
#include "stewart/model/dynamics.h"
#include "stewart/model/kinematics.h"

namespace stewart {
namespace {

using test::Compare;
using test::MatrixNear;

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
  const Matrix12d A_fd = test::CentralDifferenceJacobian(
      [&](const Vector12d& chi) { return CalcStateDerivative(model, chi, op.u0, zero, zero); },
      op.chi0, test::kCentralDifferenceStep);
  const Matrix12x6d D_fd = test::CentralDifferenceJacobian(
      [&](const Vector6d& u) { return CalcStateDerivative(model, op.chi0, u, zero, zero); }, op.u0,
      test::kCentralDifferenceStep);
  EXPECT_TRUE(MatrixNear(jac.A, A_fd, test::kCentralDifferenceTol, Compare::kRelative));
  EXPECT_TRUE(MatrixNear(jac.D, D_fd, test::kCentralDifferenceTol, Compare::kRelative));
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
