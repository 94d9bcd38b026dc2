// The structured products of estimation/jacobian_products.h: the structural
// zeros they skip are zeros of CalcClosedFormJ_chidot_x at any state, and the
// products equal ProductByColumns's (small_products.h), the same sums in the
// same order, exactly (== compares +0 and −0 equal, the one difference the
// skipped zero terms can make).
#include "stewart/estimation/jacobian_products.h"

#include <random>

#include <gtest/gtest.h>

#include "stewart/common/small_products.h"
#include "stewart/model/augmented_model.h"
#include "stewart/model/dynamics.h"
#include "stewart/model/kinematics.h"
#include "stewart/model/platform_model.h"

namespace stewart {
namespace {

// Whether entry (i, j) of ∂χ̇/∂x may be non-zero: the block table of
// jacobian_products.h (3×3 blocks: rows ṫ θ̇ ẗ ω̇, columns t θ ṫ ω f r).
bool MayBeNonZero(int i, int j) {
  constexpr bool kBlocks[4][6] = {{false, false, true, false, false, false},
                                  {false, true, false, true, false, false},
                                  {true, true, false, false, true, false},
                                  {true, true, false, true, true, true}};
  if (i < 3 && j >= 6 && j < 9) return i == j - 6;  // ṫ: the identity
  return kBlocks[i / 3][j / 3];
}

// A state the filter meets away from any symmetry (the home pose has exact
// zeros of its own), and a held input.
struct Point {
  Vector12d chi;
  Vector6d u;
  Vector3d f, r;
};

Point RandomPoint(std::mt19937& gen, const PlatformModel& model) {
  std::uniform_real_distribution<double> s(-1, 1);
  Point p;
  for (int k = 0; k < 12; ++k) p.chi(k) = s(gen);
  p.chi.head<3>() = model.home().head<3>() + 0.1 * p.chi.head<3>();
  p.chi.segment<3>(3) *= 0.3;
  p.chi.segment<3>(6) *= 0.3;
  p.chi.segment<3>(9) *= 0.5;
  p.u = CalcHoverForces(model, model.home());
  for (int k = 0; k < 6; ++k) p.u(k) += 5 * s(gen);
  for (int k = 0; k < 3; ++k) {
    p.f(k) = 20 * s(gen);
    p.r(k) = 0.3 * s(gen);
  }
  return p;
}

TEST(JacobianProducts, TheSkippedEntriesAreZeroAtAnyStateAndTheOthersAreNot) {
  const PlatformModel model{PlatformParameters{}};
  std::mt19937 gen(16);
  Eigen::Matrix<bool, 12, 18> seen_non_zero = Eigen::Matrix<bool, 12, 18>::Constant(false);
  for (int trial = 0; trial < 200; ++trial) {
    const Point p = RandomPoint(gen, model);
    const Matrix12x18d J = CalcClosedFormJ_chidot_x(model, p.chi, p.u, p.f, p.r);
    for (int i = 0; i < 12; ++i) {
      for (int j = 0; j < 18; ++j) {
        if (!MayBeNonZero(i, j)) {
          ASSERT_EQ(J(i, j), 0.0) << "(" << i << ", " << j << ") at trial " << trial;
        } else if (J(i, j) != 0.0) {
          seen_non_zero(i, j) = true;
        }
      }
    }
  }
  // The table is not looser than needed: each block it keeps has entries
  // that are non-zero somewhere (a block of exact zeros would be a missed
  // saving).
  for (int I = 0; I < 4; ++I) {
    for (int J = 0; J < 6; ++J) {
      if (!MayBeNonZero(3 * I, 3 * J)) continue;
      EXPECT_TRUE((seen_non_zero.block<3, 3>(3 * I, 3 * J).any())) << "block " << I << ", " << J;
    }
  }
}

// Equal entry by entry (+0 == −0).
template <int n>
bool Same(const Eigen::Matrix<double, 12, n>& a, const Eigen::Matrix<double, 12, n>& b) {
  return (a.array() == b.array()).all();
}

TEST(JacobianProducts, EqualTheDenseProductsExactly) {
  const PlatformModel model{PlatformParameters{}};
  std::mt19937 gen(61);
  std::normal_distribution<double> z(0, 1);
  for (int trial = 0; trial < 100; ++trial) {
    const Point p = RandomPoint(gen, model);
    const double dt = 1e-3;
    const Matrix12x18d M1 = CalcClosedFormJ_chidot_x(model, p.chi, p.u, p.f, p.r) * dt;
    const Matrix12d M11 = M1.leftCols<12>();
    Matrix12d A;
    Eigen::Matrix<double, 12, 18> B;
    for (int i = 0; i < 12; ++i) {
      for (int j = 0; j < 12; ++j) A(i, j) = z(gen);
      for (int j = 0; j < 18; ++j) B(i, j) = z(gen);
    }
    const Matrix12d series_arg = 0.5 * Matrix12d::Identity() + M11 / 6.0;
    EXPECT_TRUE(Same(internal::MotionJacobianTimes(M11, series_arg),
                     internal::ProductByColumns(M11, series_arg)))
        << trial;
    EXPECT_TRUE(Same(internal::MotionJacobianTimes(M11, B), internal::ProductByColumns(M11, B)))
        << trial;
    EXPECT_TRUE(Same(internal::TimesMotionJacobian(A, M1), internal::ProductByColumns(A, M1)))
        << trial;
    EXPECT_TRUE(Same(internal::TimesMotionJacobian(A, M11), internal::ProductByColumns(A, M11)))
        << trial;
  }
}

}  // namespace
}  // namespace stewart
