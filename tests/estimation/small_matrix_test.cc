// The fixed-size Cholesky factorisation of common/small_cholesky.h at the
// filter's sizes (9, 12, 18), the NEES built on it, and the products of
// common/small_products.h, against Eigen's LLT, LDLT and dense products
// (independent implementations). tests/common/small_cholesky_test.cc checks
// the factor's positive-definiteness verdict against known eigenvalues.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "stewart/common/small_cholesky.h"
#include "stewart/common/small_products.h"
#include "stewart/estimation/motion_nees.h"

namespace stewart {
namespace {

// Sums of at most 18 products of O(1) entries in another order than Eigen's,
// and (for the factor) square roots and divisions by pivots ≥ 1 (the
// matrices below are I + a PSD part): a few ulps of the largest entry.
// 1e-13 of it leaves a margin of ~100; a wrong index or a missing term is
// O(1) off.
constexpr double kTol = 1e-13;

template <int r, int c>
Eigen::Matrix<double, r, c> Random(std::mt19937& gen) {
  std::normal_distribution<double> z(0, 1);
  Eigen::Matrix<double, r, c> M;
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) M(i, j) = z(gen);
  return M;
}

template <int n>
Eigen::Matrix<double, n, n> RandomSpd(std::mt19937& gen) {
  const Eigen::Matrix<double, n, n> A = Random<n, n>(gen);
  Eigen::Matrix<double, n, n> S = A * A.transpose() / n + Eigen::Matrix<double, n, n>::Identity();
  return (0.5 * (S + S.transpose())).eval();
}

template <class A, class B>
double MaxError(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

template <int n>
void ExpectFactorMatchesLlt(std::mt19937& gen) {
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix<double, n, n> A = RandomSpd<n>(gen);
    Eigen::Matrix<double, n, n> L = A;
    ASSERT_TRUE(FactorCholeskyInPlace(&L)) << "n = " << n;
    const Eigen::Matrix<double, n, n> L_lower = L.template triangularView<Eigen::Lower>();
    // Eigen's decompositions at dynamic size: one instantiation serves every n.
    const Eigen::MatrixXd A_dynamic = A;
    const Eigen::Matrix<double, n, n> L_eigen = A_dynamic.llt().matrixL();
    EXPECT_LE(MaxError(L_lower, L_eigen), kTol) << "n = " << n;
    const Eigen::Matrix<double, n, 1> e = Random<n, 1>(gen);
    const Eigen::VectorXd e_dynamic = e;
    const double q = e_dynamic.dot(A_dynamic.ldlt().solve(e_dynamic));
    EXPECT_NEAR(InverseQuadraticForm(L, e), q, kTol * q) << "n = " << n;
  }
}

TEST(SmallCholesky, FactorAndQuadraticFormMatchEigen) {
  std::mt19937 gen(71);
  ExpectFactorMatchesLlt<9>(gen);
  ExpectFactorMatchesLlt<12>(gen);
  ExpectFactorMatchesLlt<18>(gen);
  ExpectFactorMatchesLlt<1>(gen);
}

TEST(SmallCholesky, RejectsIndefiniteSingularAndNaN) {
  std::mt19937 gen(72);
  Eigen::Matrix<double, 12, 12> A = RandomSpd<12>(gen);
  // An eigenvalue of −1 in the last direction: the last pivot goes negative.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd{A});
  Eigen::VectorXd lambda = eig.eigenvalues();
  lambda(0) = -1.0;
  Eigen::Matrix<double, 12, 12> indefinite =
      eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
  indefinite = (0.5 * (indefinite + indefinite.transpose())).eval();
  ASSERT_NE(Eigen::MatrixXd{indefinite}.llt().info(), Eigen::Success);
  EXPECT_FALSE(FactorCholeskyInPlace(&indefinite));
  Eigen::Matrix<double, 12, 12> singular = A;
  singular.row(7).setZero();
  singular.col(7).setZero();
  EXPECT_FALSE(FactorCholeskyInPlace(&singular));
  Eigen::Matrix<double, 12, 12> nan = A;
  nan(3, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(FactorCholeskyInPlace(&nan));
}

TEST(SmallCholesky, MotionNeesEqualsTheDenseSolve) {
  std::mt19937 gen(73);
  const Matrix18d P = RandomSpd<18>(gen);
  const Vector18d x_hat = Random<18, 1>(gen);
  const Vector12d chi = Random<12, 1>(gen);
  const Vector12d e = x_hat.head<12>() - chi;
  const Eigen::MatrixXd P_chi = P.topLeftCorner<12, 12>();
  const Eigen::VectorXd e_dynamic = e;
  const double nees = e_dynamic.dot(P_chi.ldlt().solve(e_dynamic));
  EXPECT_NEAR(MotionNees(x_hat, chi, P), nees, kTol * nees);
  Matrix18d P_bad = P;
  P_bad(4, 4) = -1.0;
  EXPECT_TRUE(std::isnan(MotionNees(x_hat, chi, P_bad)));
}

template <int r, int c, int n>
void ExpectProductByColumns(std::mt19937& gen) {
  const Eigen::Matrix<double, r, c> A = Random<r, c>(gen);
  const Eigen::Matrix<double, c, n> B = Random<c, n>(gen);
  const Eigen::MatrixXd dense = Eigen::MatrixXd{A} * Eigen::MatrixXd{B};
  EXPECT_LE(MaxError(internal::ProductByColumns(A, B), dense), kTol);
  const Eigen::Matrix<double, n, c> Bt = B.transpose();
  EXPECT_LE(MaxError(internal::ProductByColumns(A, Bt.transpose()), dense), kTol);
}

TEST(SmallProducts, ProductByColumnsEqualsDense) {
  std::mt19937 gen(74);
  ExpectProductByColumns<12, 18, 18>(gen);
  ExpectProductByColumns<18, 9, 9>(gen);
  ExpectProductByColumns<12, 12, 12>(gen);
  ExpectProductByColumns<5, 1, 3>(gen);
}

// The lower triangle of U Vᵀ, added to a random start, then mirrored: the
// strictly upper blocks must stay as they were before the mirror, and the
// mirrored result must equal start's lower triangle + U Vᵀ's, mirrored.
template <int r, int c>
void ExpectLowerProduct(std::mt19937& gen) {
  using Square = Eigen::Matrix<double, r, r>;
  const Eigen::Matrix<double, r, c> U = Random<r, c>(gen), V = Random<r, c>(gen);
  const Square start = Random<r, r>(gen);
  Square out = start;
  internal::AddLowerProduct(U, V, &out);
  const Square full = start + Eigen::MatrixXd{Eigen::MatrixXd{U} * Eigen::MatrixXd{V}.transpose()};
  Square lower_expected = full.template triangularView<Eigen::Lower>();
  Square lower_got = out.template triangularView<Eigen::Lower>();
  EXPECT_LE(MaxError(lower_got, lower_expected), kTol) << r << "×" << c;
  constexpr int b = internal::LowerBlockSize(r);
  for (int j = 0; j < r; ++j) {
    for (int i = 0; i < j; ++i) {
      if (i / b < j / b) {  // a strictly upper block: untouched
        EXPECT_EQ(out(i, j), start(i, j)) << r << "×" << c;
      }
    }
  }
  internal::MirrorLower(&out);
  EXPECT_TRUE(out == out.transpose()) << out - out.transpose();
  Square expected = lower_expected;
  internal::MirrorLower(&expected);
  EXPECT_LE(MaxError(out, expected), kTol) << r << "×" << c;
}

TEST(SmallProducts, LowerProductEqualsDenseOnEveryBlockSize) {
  std::mt19937 gen(75);
  ExpectLowerProduct<18, 9>(gen);   // 6×6 blocks, one inner chunk
  ExpectLowerProduct<12, 18>(gen);  // 6×6 blocks, two chunks of 9
  ExpectLowerProduct<8, 12>(gen);   // 4×4 blocks, chunks of 6
  ExpectLowerProduct<9, 7>(gen);    // 3×3 blocks, one chunk of 7
  ExpectLowerProduct<10, 5>(gen);   // 2×2 blocks
  ExpectLowerProduct<7, 4>(gen);    // 1×1 blocks
}

}  // namespace
}  // namespace stewart
