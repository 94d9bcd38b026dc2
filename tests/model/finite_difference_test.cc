// The tests' finite-difference helper (tests/finite_difference.h) on a
// function whose Jacobian and whose central-difference error are known.
#include "finite_difference.h"

#include <cmath>

#include <gtest/gtest.h>

#include "eigen_matrix_compare.h"

namespace stewart {
namespace {

using test::CentralDifferenceJacobian;
using test::MatrixNear;

// f(x) = [x₀³; x₀ x₁; sin x₂]: its central difference with step h_k is exact
// but for the cubic, where it is 3x₀² + h₀² (the truncation term h²f'''/6
// with f''' = 6), so each column shows which step it was taken with.
Eigen::Vector3d F(const Eigen::Vector3d& x) {
  return Eigen::Vector3d(x(0) * x(0) * x(0), x(0) * x(1), std::sin(x(2)));
}

TEST(FiniteDifference, CentralDifferencesWithAStepPerCoordinate) {
  const Eigen::Vector3d x(0.7, -1.3, 0.4);
  const Eigen::Vector3d steps(1e-2, 1e-3, 1e-4);
  const Eigen::Matrix3d J = CentralDifferenceJacobian(F, x, steps);
  Eigen::Matrix3d expected;
  expected << 3 * x(0) * x(0) + steps(0) * steps(0), 0, 0,  //
      x(1), x(0), 0,                                        //
      0, 0, std::cos(x(2));
  // Rounding eps·|f|/h ≤ 2e-16 · 1 / 1e-4 = 2e-12 for the sine column; the
  // sine's own truncation h²/6 ≈ 2e-9 at h = 1e-4 sets the bound.
  EXPECT_TRUE(MatrixNear(J, expected, 1e-8));
  // The cubic's h₀² = 1e-4 is visible: a step mix-up would show here.
  EXPECT_NEAR(J(0, 0) - 3 * x(0) * x(0), 1e-4, 1e-10);
}

TEST(FiniteDifference, OneStepForAllCoordinates) {
  const Eigen::Vector3d x(0.7, -1.3, 0.4);
  const Eigen::Matrix3d J = CentralDifferenceJacobian(F, x, 1e-3);
  EXPECT_NEAR(J(0, 0), 3 * x(0) * x(0) + 1e-6, 1e-10);
  EXPECT_NEAR(J(2, 2), std::cos(x(2)), 1e-6);  // truncation cos·h²/6 ≈ 2e-7
}

}  // namespace
}  // namespace stewart
