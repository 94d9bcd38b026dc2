// The motion NEES (estimation/motion_nees.h) against eᵀP_χχ⁻¹e computed here
// (a diagonal P summed by hand; a dense one by Eigen's LDLT), NaN when the
// motion block is not positive definite, and MotionNeesFromFactor — from the
// Cholesky factor of the whole 18×18 P, as the closed loop computes it for
// the metrics and the trace — equal to MotionNees bit for bit.
#include "stewart/estimation/motion_nees.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

namespace stewart {
namespace {

TEST(MotionNees, DiagonalCovarianceIsTheSumOfSquaredScaledErrors) {
  Vector18d x_hat;
  Vector12d chi;
  Matrix18d P = Matrix18d::Zero();
  for (int i = 0; i < 18; ++i) {
    x_hat(i) = 0.1 * i - 0.5;
    P(i, i) = 1e-4 * (i + 1);
  }
  for (int i = 0; i < 12; ++i) chi(i) = 0.3 * std::sin(i);
  double sum = 0;
  for (int i = 0; i < 12; ++i) sum += std::pow(x_hat(i) - chi(i), 2) / P(i, i);
  // A Cholesky solve against a plain sum of 12 terms: rounding only.
  EXPECT_NEAR(MotionNees(x_hat, chi, P), sum, 1e-13 * sum);
}

TEST(MotionNees, FromTheWholeFactorEqualsTheMotionBlocksBitForBit) {
  std::mt19937 rng(21);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 200; ++trial) {
    // P = GGᵀ + εI with entries of very different scales (the filter's P
    // spans 1e-14 … 1 on its diagonal).
    Matrix18d G;
    for (int i = 0; i < 18; ++i) {
      const double scale = std::pow(10.0, -6.0 + 6.0 * (i % 7) / 6.0);
      for (int j = 0; j < 18; ++j) G(i, j) = scale * normal(rng);
    }
    const Matrix18d P = G * G.transpose() + 1e-14 * Matrix18d::Identity();
    Vector18d x_hat;
    Vector12d chi;
    for (int i = 0; i < 18; ++i) x_hat(i) = 1e-3 * normal(rng);
    for (int i = 0; i < 12; ++i) chi(i) = 1e-3 * normal(rng);

    Matrix18d L = P;
    ASSERT_TRUE(FactorCholeskyInPlace(&L)) << trial;
    const double nees = MotionNees(x_hat, chi, P);
    const Matrix12d L_chi = L.topLeftCorner<12, 12>();
    EXPECT_EQ(MotionNeesFromFactor(x_hat, chi, L_chi), nees) << trial;  // bit for bit

    const Matrix12d P_chi = P.topLeftCorner<12, 12>();
    const Vector12d e = x_hat.head<12>() - chi;
    const double reference = e.dot(Eigen::LDLT<Matrix12d>(P_chi).solve(e));
    EXPECT_NEAR(nees, reference, 1e-8 * reference) << trial;  // P_χχ's condition ≲ 1e8
  }
}

TEST(MotionNees, NotPositiveDefiniteIsNaN) {
  Matrix18d P = Matrix18d::Identity();
  P(4, 4) = -1e-9;
  EXPECT_TRUE(std::isnan(MotionNees(Vector18d::Zero(), Vector12d::Ones(), P)));
  P(4, 4) = std::nan("");
  EXPECT_TRUE(std::isnan(MotionNees(Vector18d::Zero(), Vector12d::Ones(), P)));
}

}  // namespace
}  // namespace stewart
