#include "stewart/model/augmented_model.h"

#include <random>

#include <gtest/gtest.h>

#include "eigen_matrix_compare.h"

namespace stewart {
namespace {

using test::Compare;
using test::MatrixNear;

// Central differences with step h = 1e-6: truncation O(h²·|f'''|) ≈ 1e-10 and
// rounding O(eps·|f|/h) ≈ 1e-9 for |f| ~ 10; the relative 1e-6 bound
// leaves three orders of margin.
constexpr double kFdStep = 1e-6;
constexpr double kFdTol = 1e-6;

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

TEST(AugmentedModel, StateJacobianMatchesFiniteDifferences) {
  const PlatformModel model;
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> uu(0, 10);
  for (int n = 0; n < 20; ++n) {
    const Vector18d x = RandomFilterState(gen, model);
    Vector6d u;
    for (int k = 0; k < 6; ++k) u(k) = uu(gen);
    const Matrix18d A = CalcClosedFormJ_xdot_x(model, x, u);
    Matrix18d A_fd;
    for (int k = 0; k < 18; ++k) {
      const Vector18d dx = Vector18d::Unit(k) * kFdStep;
      A_fd.col(k) = (CalcAugmentedStateDerivative(model, x + dx, u) -
                     CalcAugmentedStateDerivative(model, x - dx, u)) /
                    (2 * kFdStep);
    }
    EXPECT_TRUE(MatrixNear(A, A_fd, kFdTol, Compare::kRelative));
    EXPECT_TRUE(MatrixNear(A.bottomRows<6>(), Mat<double, 6, 18>::Zero(), 0.0));
  }
}

TEST(AugmentedModel, MeasurementJacobianMatchesFiniteDifferences) {
  const PlatformModel model;
  std::mt19937 gen(12);
  for (int n = 0; n < 20; ++n) {
    const Vector18d x = RandomFilterState(gen, model);
    const Matrix9x18d H = CalcMeasurementJacobian(model, x);
    Matrix9x18d H_fd;
    for (int k = 0; k < 18; ++k) {
      const Vector18d dx = Vector18d::Unit(k) * kFdStep;
      H_fd.col(k) = (CalcMeasurement(model, x + dx) - CalcMeasurement(model, x - dx)) / (2 * kFdStep);
    }
    EXPECT_TRUE(MatrixNear(H, H_fd, kFdTol, Compare::kRelative));
  }
}

TEST(AugmentedModel, PlantJacobiansMatchFiniteDifferences) {
  const PlatformModel model;
  std::mt19937 gen(13);
  for (int n = 0; n < 20; ++n) {
    const Vector18d x = RandomFilterState(gen, model);
    const Vector12d chi = x.head<12>();
    const Vector3d f = x.segment<3>(state::kForce), r = x.segment<3>(state::kPoint);
    const Vector6d u = CalcHoverForces(model, model.home()) + Vector6d::Random();
    const PlantJacobians J = CalcAutoDiffJ_chidot_chi_u(model, chi, u, f, r);
    Matrix12d A_fd;
    Matrix12x6d D_fd;
    for (int k = 0; k < 12; ++k) {
      const Vector12d d = Vector12d::Unit(k) * kFdStep;
      A_fd.col(k) = (CalcStateDerivative(model, chi + d, u, f, r) -
                     CalcStateDerivative(model, chi - d, u, f, r)) /
                    (2 * kFdStep);
    }
    for (int k = 0; k < 6; ++k) {
      const Vector6d d = Vector6d::Unit(k) * kFdStep;
      D_fd.col(k) = (CalcStateDerivative(model, chi, u + d, f, r) -
                     CalcStateDerivative(model, chi, u - d, f, r)) /
                    (2 * kFdStep);
    }
    EXPECT_TRUE(MatrixNear(J.A, A_fd, kFdTol, Compare::kRelative));
    EXPECT_TRUE(MatrixNear(J.D, D_fd, kFdTol, Compare::kRelative));
  }
}

}  // namespace
}  // namespace stewart
