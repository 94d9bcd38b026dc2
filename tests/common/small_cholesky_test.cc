// The loop Cholesky of common/small_cholesky.h against Eigen::LLT (its
// factor) and against matrices of known eigenvalues (its decision).
#include "stewart/common/small_cholesky.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/QR>

namespace stewart {
namespace {

// Q·diag(lambda)·Qᵀ with a random orthogonal Q.
template <int N>
Eigen::Matrix<double, N, N> WithEigenvalues(const Eigen::Matrix<double, N, 1>& lambda,
                                            std::mt19937_64* rng) {
  std::normal_distribution<double> g;
  Eigen::Matrix<double, N, N> a;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) a(i, j) = g(*rng);
  // Eigen's decompositions at dynamic size: one instantiation serves every N.
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ();
  const Eigen::MatrixXd product = q * lambda.asDiagonal() * q.transpose();
  return product;
}

TEST(SmallCholesky, FactorIsEigensOnRandomPositiveDefiniteMatrices) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.01, 10);
  for (int k = 0; k < 200; ++k) {
    Eigen::Matrix<double, 6, 1> lambda;
    for (int i = 0; i < 6; ++i) lambda(i) = u(rng);
    const Eigen::Matrix<double, 6, 6> a = WithEigenvalues<6>(lambda, &rng);
    Eigen::Matrix<double, 6, 6> l = a;
    ASSERT_TRUE(FactorCholeskyInPlace(&l));
    const Eigen::Matrix<double, 6, 6> expected = Eigen::LLT<Eigen::MatrixXd>(a).matrixL();
    const Eigen::Matrix<double, 6, 6> got = l.triangularView<Eigen::Lower>();
    // Two backward-stable factorisations of a matrix of condition ≤ 1000:
    // factors equal to ~1e-12 relative.
    EXPECT_LT((got - expected).norm(), 1e-12 * expected.norm()) << k;
  }
}

// The factor by its definition, element by element in plain loops:
// L(i, k) = (A(i, k) − Σ_{j<k} L(i, j) L(k, j)) / L(k, k) for i > k, j
// ascending, L(k, k) = √(A(k, k) − Σ_{j<k} L(k, j)²).
template <int N>
Eigen::Matrix<double, N, N> ReferenceFactor(const Eigen::Matrix<double, N, N>& a) {
  Eigen::Matrix<double, N, N> l = Eigen::Matrix<double, N, N>::Zero();
  for (int k = 0; k < N; ++k) {
    for (int i = k; i < N; ++i) {
      double c = a(i, k);
      for (int j = 0; j < k; ++j) c -= l(i, j) * l(k, j);
      l(i, k) = c;
    }
    const double l_kk = std::sqrt(l(k, k));
    for (int i = k + 1; i < N; ++i) l(i, k) /= l_kk;
    l(k, k) = l_kk;
  }
  return l;
}

template <int N>
void ExpectFactorIsTheDefinitionsBitForBit(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.01, 10);
  for (int k = 0; k < 50; ++k) {
    Eigen::Matrix<double, N, 1> lambda;
    for (int i = 0; i < N; ++i) lambda(i) = u(*rng);
    Eigen::Matrix<double, N, N> a = WithEigenvalues<N>(lambda, rng);
    a = (0.5 * (a + a.transpose())).eval();
    Eigen::Matrix<double, N, N> l = a;
    ASSERT_TRUE(FactorCholeskyInPlace(&l));
    const Eigen::Matrix<double, N, N> expected = ReferenceFactor<N>(a);
    for (int j = 0; j < N; ++j) {
      for (int i = 0; i < N; ++i) {
        if (i >= j) {
          ASSERT_EQ(l(i, j), expected(i, j))
              << "n " << N << ", matrix " << k << ", (" << i << ", " << j << ")";
        } else {
          ASSERT_EQ(l(i, j), a(i, j)) << "the strict upper triangle is left as it was";
        }
      }
    }
  }
}

TEST(SmallCholesky, FactorIsItsDefinitionBitForBit) {
  // The loops (whole columns, then compile-time tails) must do the same
  // operations on every element of L in the same order as the definition,
  // so the same bits, at every size the product factors.
  std::mt19937_64 rng(5);
  ExpectFactorIsTheDefinitionsBitForBit<1>(&rng);
  ExpectFactorIsTheDefinitionsBitForBit<6>(&rng);
  ExpectFactorIsTheDefinitionsBitForBit<9>(&rng);
  ExpectFactorIsTheDefinitionsBitForBit<12>(&rng);
  ExpectFactorIsTheDefinitionsBitForBit<18>(&rng);
}

TEST(SmallCholesky, DecidesPositiveDefinitenessByTheSmallestEigenvalue) {
  std::mt19937_64 rng(4);
  for (const double smallest : {1e-3, -1e-3, 0.5, -0.5}) {
    Eigen::Matrix<double, 3, 1> lambda(2.0, smallest, 1.0);
    EXPECT_EQ(IsPositiveDefinite<3>(WithEigenvalues<3>(lambda, &rng)), smallest > 0) << smallest;
  }
  Eigen::Matrix2d nan = Eigen::Matrix2d::Identity();
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(IsPositiveDefinite<2>(nan));
  EXPECT_FALSE(IsPositiveDefinite<2>(Eigen::Matrix2d::Zero()));
  EXPECT_TRUE(IsPositiveDefinite<1>(Eigen::Matrix<double, 1, 1>(4.0)));
}

}  // namespace
}  // namespace stewart
