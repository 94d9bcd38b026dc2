// The generic EKF core on a linear model, against a textbook linear Kalman
// filter written out here.
#include "stewart/estimation/kalman_filter.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "eigen_matrix_compare.h"
#include "stewart/estimation/mh_ekf_filters.h"

namespace stewart {
namespace {

using test::Compare;
using test::MatrixNear;

using Vector2 = Eigen::Vector2d;
using Vector4 = Eigen::Vector4d;
using Matrix2 = Eigen::Matrix2d;
using Matrix4 = Eigen::Matrix4d;
using Matrix4x2 = Eigen::Matrix<double, 4, 2>;
using Matrix2x4 = Eigen::Matrix<double, 2, 4>;

// x_{k+1} = Φ x_k + Γ u_k, y = H x: a linear model in the EKF's Model
// concept. Its Jacobians are Φ and H themselves, so the EKF must reduce to
// the linear Kalman filter exactly (up to rounding).
struct LinearModel {
  static constexpr int kStates = 4;
  static constexpr int kMeasurements = 2;
  using Input = Vector2;

  Matrix4 Phi;
  Matrix4x2 Gamma;
  Matrix2x4 H;
  // Makes the outputs non-finite, to exercise the failure outcomes.
  bool poison_jacobian = false;

  Vector4 Predict(const Vector4& x, const Input& u, double /*dt: fixed-step model*/,
                  Matrix4* Phi_out) const {
    *Phi_out = Phi;
    return Phi * x + Gamma * u;
  }
  Vector2 Measure(const Vector4& x, Matrix2x4* H_out) const {
    *H_out = H;
    if (poison_jacobian) (*H_out)(0, 0) = std::numeric_limits<double>::quiet_NaN();
    return H * x;
  }
};

using LinearEkf = ExtendedKalmanFilter<LinearModel>;

Matrix4 RandomSpd4(std::mt19937& gen, double scale) {
  std::normal_distribution<double> n(0, 1);
  Matrix4 L;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) L(i, j) = n(gen);
  return scale * (L * L.transpose() + Matrix4::Identity());
}

// A random Φ with spectral radius 0.99 (a bounded truth over 200 steps but
// with strong coupling), random Γ and H; Q, R random SPD.
struct Problem {
  LinearModel model;
  Matrix4 Q, P0;
  Matrix2 R;
  Vector4 x0;
};

Problem MakeProblem(unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> n(0, 1);
  Problem p;
  Matrix4 Phi;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) Phi(i, j) = n(gen);
  const double radius = Phi.eigenvalues().cwiseAbs().maxCoeff();
  p.model.Phi = 0.99 / radius * Phi;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) p.model.Gamma(i, j) = n(gen);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 4; ++j) p.model.H(i, j) = n(gen);
  p.Q = RandomSpd4(gen, 0.01);
  p.P0 = RandomSpd4(gen, 1.0);
  const Matrix4 r_big = RandomSpd4(gen, 0.1);
  p.R = r_big.topLeftCorner<2, 2>();
  for (int i = 0; i < 4; ++i) p.x0(i) = n(gen);
  return p;
}

// The textbook linear Kalman filter (simple covariance update, explicit inverse).
struct TextbookKf {
  Vector4 x;
  Matrix4 P;
  void Predict(const Problem& p, const Vector2& u) {
    x = p.model.Phi * x + p.model.Gamma * u;
    P = p.model.Phi * P * p.model.Phi.transpose() + p.Q;
  }
  // Returns νᵀS⁻¹ν.
  double Update(const Problem& p, const Vector2& y) {
    const Matrix2x4& H = p.model.H;
    const Matrix2 S = H * P * H.transpose() + p.R;
    const Matrix4x2 K = P * H.transpose() * S.inverse();
    const Vector2 nu = y - H * x;
    x = x + K * nu;
    P = (Matrix4::Identity() - K * H) * P;
    return nu.dot(S.inverse() * nu);
  }
};

// Joseph and simple forms are algebraically equal for the optimal gain; in
// floating point they differ by rounding, a few ulps of P's O(1) entries per
// step, and the filter's contraction keeps these from accumulating over 200
// steps. 1e-12 is ~5000 ulps of 1.
constexpr double kTextbookTol = 1e-12;
constexpr int kSteps = 200;

TEST(KalmanFilterLinear, EqualsTextbookKalmanFilterStepForStep) {
  const Problem p = MakeProblem(2024);
  LinearEkf ekf(p.model, p.x0, p.P0, p.Q, p.R);
  TextbookKf kf{p.x0, p.P0};

  // Truth with process and measurement noise from a fixed seed.
  std::mt19937 gen(7);
  std::normal_distribution<double> n(0, 1);
  const Matrix4 Lq = Eigen::LLT<Matrix4>(p.Q).matrixL();
  const Matrix2 Lr = Eigen::LLT<Matrix2>(p.R).matrixL();
  Vector4 x_true =
      p.x0 + Eigen::LLT<Matrix4>(p.P0).matrixL() * Vector4(n(gen), n(gen), n(gen), n(gen));
  Vector2 u = Vector2::Zero();
  double max_state_scale = 0;
  for (int k = 0; k < kSteps; ++k) {
    if (k > 0) {
      x_true =
          p.model.Phi * x_true + p.model.Gamma * u + Lq * Vector4(n(gen), n(gen), n(gen), n(gen));
      ASSERT_TRUE(ekf.Predict(u, 1e-3));
      kf.Predict(p, u);
      ASSERT_TRUE(MatrixNear(ekf.state(), kf.x, kTextbookTol, Compare::kRelative)) << "step " << k;
      ASSERT_TRUE(MatrixNear(ekf.covariance(), kf.P, kTextbookTol, Compare::kRelative))
          << "step " << k;
    }
    const Vector2 y = p.model.H * x_true + Lr * Vector2(n(gen), n(gen));
    const LinearEkf::UpdateResult result = ekf.Update(y);
    const Vector2 nu_expected = y - p.model.H * kf.x;
    const double nis_expected = kf.Update(p, y);
    ASSERT_TRUE(result.status.ok()) << "step " << k;
    EXPECT_TRUE(MatrixNear(result.innovation, nu_expected, kTextbookTol, Compare::kRelative));
    EXPECT_NEAR(result.nis, nis_expected, kTextbookTol * std::max(1.0, nis_expected))
        << "step " << k;
    ASSERT_TRUE(MatrixNear(ekf.state(), kf.x, kTextbookTol, Compare::kRelative)) << "step " << k;
    ASSERT_TRUE(MatrixNear(ekf.covariance(), kf.P, kTextbookTol, Compare::kRelative))
        << "step " << k;

    // P stays exactly symmetric (it is symmetrised) and positive definite.
    const Matrix4& P = ekf.covariance();
    EXPECT_TRUE(MatrixNear(P, P.transpose(), 0.0)) << "step " << k;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix4>(P).eigenvalues().minCoeff(), 0.0)
        << "step " << k;

    // A control input that changes every step, so that Γu is exercised.
    u = Vector2(std::sin(0.1 * k), std::cos(0.07 * k));
    max_state_scale = std::max(max_state_scale, x_true.cwiseAbs().maxCoeff());
  }
  // The test is only meaningful if the trajectory is not trivially zero.
  EXPECT_GT(max_state_scale, 0.1);
}

TEST(KalmanFilterLinear, NisIsChiSquareOnAverage) {
  // With the filter's model equal to the truth's, ν ~ N(0, S) and the NIS is
  // χ² with 2 degrees of freedom: mean 2, variance 4. Over 4000 samples the
  // mean has std sqrt(4/4000) ≈ 0.032 (samples are independent for the
  // optimal filter); 5σ ≈ 0.16 makes a false alarm impossible in practice
  // for this fixed seed while catching a mis-scaled S (factor 2 → mean 1 or 4).
  constexpr int kSamples = 4000;
  constexpr double kMeanTol = 0.16;
  const Problem p = MakeProblem(99);
  LinearEkf ekf(p.model, p.x0, p.P0, p.Q, p.R);
  std::mt19937 gen(8);
  std::normal_distribution<double> n(0, 1);
  const Matrix4 Lq = Eigen::LLT<Matrix4>(p.Q).matrixL();
  const Matrix2 Lr = Eigen::LLT<Matrix2>(p.R).matrixL();
  Vector4 x_true =
      p.x0 + Eigen::LLT<Matrix4>(p.P0).matrixL() * Vector4(n(gen), n(gen), n(gen), n(gen));
  const Vector2 u(0.3, -0.2);
  double nis_sum = 0;
  for (int k = 0; k < kSamples; ++k) {
    if (k > 0) {
      x_true =
          p.model.Phi * x_true + p.model.Gamma * u + Lq * Vector4(n(gen), n(gen), n(gen), n(gen));
      ASSERT_TRUE(ekf.Predict(u, 1e-3));
    }
    const auto result = ekf.Update(p.model.H * x_true + Lr * Vector2(n(gen), n(gen)));
    ASSERT_TRUE(result.status.ok());
    nis_sum += result.nis;
  }
  EXPECT_NEAR(nis_sum / kSamples, 2.0, kMeanTol);
}

TEST(KalmanFilterUpdate, NonFiniteMeasurementIsRejectedAndLeavesStateUnchanged) {
  const Problem p = MakeProblem(5);
  LinearEkf ekf(p.model, p.x0, p.P0, p.Q, p.R);
  ASSERT_TRUE(ekf.Predict(Vector2(1, 2), 1e-3));
  const Vector4 x_before = ekf.state();
  const Matrix4 P_before = ekf.covariance();
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    const auto result = ekf.Update(Vector2(0.5, bad));
    EXPECT_FALSE(result.status.ok());
    EXPECT_TRUE(std::isnan(result.nis));
    EXPECT_TRUE(MatrixNear(ekf.state(), x_before, 0.0));
    EXPECT_TRUE(MatrixNear(ekf.covariance(), P_before, 0.0));
  }
  // The filter is still usable afterwards.
  EXPECT_TRUE(ekf.Update(Vector2(0.5, 0.25)).status.ok());
  EXPECT_FALSE(MatrixNear(ekf.state(), x_before, 0.0));
}

TEST(KalmanFilterUpdate, NonFiniteJacobianIsRejectedAndLeavesStateUnchanged) {
  Problem p = MakeProblem(6);
  p.model.poison_jacobian = true;
  LinearEkf ekf(p.model, p.x0, p.P0, p.Q, p.R);
  const auto result = ekf.Update(Vector2(0.1, 0.2));
  EXPECT_FALSE(result.status.ok());
  EXPECT_TRUE(MatrixNear(ekf.state(), p.x0, 0.0));
  EXPECT_TRUE(MatrixNear(ekf.covariance(), p.P0, 0.0));
}

TEST(KalmanFilterPredict, NonFiniteInputIsRejectedAndLeavesStateUnchanged) {
  const Problem p = MakeProblem(7);
  LinearEkf ekf(p.model, p.x0, p.P0, p.Q, p.R);
  EXPECT_FALSE(ekf.Predict(Vector2(std::numeric_limits<double>::quiet_NaN(), 0), 1e-3));
  EXPECT_TRUE(MatrixNear(ekf.state(), p.x0, 0.0));
  EXPECT_TRUE(MatrixNear(ekf.covariance(), p.P0, 0.0));
}

TEST(KalmanFilterConstruction, RejectsInvalidCovariances) {
  const Problem p = MakeProblem(9);
  Matrix4 asymmetric = p.P0;
  asymmetric(0, 1) += 0.1;
  EXPECT_THROW(LinearEkf(p.model, p.x0, asymmetric, p.Q, p.R), std::invalid_argument);
  EXPECT_THROW(LinearEkf(p.model, p.x0, -p.P0, p.Q, p.R), std::invalid_argument);
  EXPECT_THROW(LinearEkf(p.model, p.x0, p.P0, p.Q, Matrix2::Zero()), std::invalid_argument);
  Vector4 bad_x = p.x0;
  bad_x(2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(LinearEkf(p.model, bad_x, p.P0, p.Q, p.R), std::invalid_argument);
  // Zero Q (a perfect model) is positive semi-definite and allowed, as is a
  // singular one that is not zero (the Cholesky rejects both; the pivoting
  // LDLT then decides); an indefinite one is not, nor a singular R.
  EXPECT_NO_THROW(LinearEkf(p.model, p.x0, p.P0, Matrix4::Zero(), p.R));
  const Vector4 singular(1e-6, 0, 1e-6, 1e-6);
  EXPECT_NO_THROW(LinearEkf(p.model, p.x0, p.P0, Matrix4(singular.asDiagonal()), p.R));
  const Vector4 indefinite(1e-6, -1e-12, 1e-6, 1e-6);
  EXPECT_THROW(LinearEkf(p.model, p.x0, p.P0, Matrix4(indefinite.asDiagonal()), p.R),
               std::invalid_argument);
  EXPECT_THROW(LinearEkf(p.model, p.x0, p.P0, p.Q, Matrix2(Eigen::Vector2d(1, 0).asDiagonal())),
               std::invalid_argument);
}

TEST(HypothesisFilterRestart, SymmetrisesWithoutTheDefinitenessCheck) {
  // Restart (mh-ekf's re-seeding, whose moments are positive semi-definite
  // by construction; estimation/mh_ekf_filters.h) takes x and (P + Pᵀ)/2
  // as they are: an exactly symmetric P bit for bit, an asymmetric one
  // averaged; it rejects non-finite values, and leaves definiteness to the
  // checks after each update.
  const Problem p = MakeProblem(11);
  HypothesisFilter<LinearModel> ekf(p.model, p.x0, p.P0, p.Q, p.R);
  const Vector4 x(0.1, -0.2, 0.3, 0.4);
  Matrix4 P = 2.0 * p.P0;
  ekf.Restart(x, P);
  EXPECT_EQ(ekf.state(), x);
  EXPECT_EQ(ekf.covariance(), P);
  P(0, 1) += 0.25;
  ekf.Restart(x, P);
  EXPECT_EQ(ekf.covariance()(0, 1), ekf.covariance()(1, 0));
  EXPECT_EQ(ekf.covariance()(0, 1), 0.5 * (P(0, 1) + P(1, 0)));
  EXPECT_NO_THROW(ekf.Restart(x, -p.P0));  // not factorised
  Matrix4 nan = p.P0;
  nan(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ekf.Restart(x, nan), std::invalid_argument);
  Vector4 bad_x = x;
  bad_x(1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ekf.Restart(bad_x, p.P0), std::invalid_argument);
}

}  // namespace
}  // namespace stewart
