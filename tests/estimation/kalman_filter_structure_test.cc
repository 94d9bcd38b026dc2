// The structure-exploiting products of ExtendedKalmanFilter (the model traits
// kConstantStates and kMeasuredStates, estimation/kalman_filter.h) against
// the dense formulas of doc/model.md "Extended Kalman filter" written out
// here: P⁻ = Φ P Φᵀ + Q and the Joseph update (Algorithm 1 lines 3, 5–7).
#include <array>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "stewart/estimation/kalman_filter.h"
#include "stewart/estimation/platform_filter.h"
#include "stewart/model/dynamics.h"

namespace stewart {
namespace {

constexpr int kN = 18, kM = 9, kC = 6;
using StateMatrix = Eigen::Matrix<double, kN, kN>;
using StateVector = Eigen::Matrix<double, kN, 1>;
using MeasMatrix = Eigen::Matrix<double, kM, kM>;
using MeasVector = Eigen::Matrix<double, kM, 1>;
using MeasJacobian = Eigen::Matrix<double, kM, kN>;

// A linear model with the platform's shape and declared structure: its last
// kC states are constant and h reads states 0–5 and 15–17 only. Φ and H are
// set by the test, so they may also break the declared structure.
struct StructuredLinearModel {
  static constexpr int kStates = kN;
  static constexpr int kMeasurements = kM;
  static constexpr int kConstantStates = kC;
  static constexpr std::array<int, 9> kMeasuredStates = {0, 1, 2, 3, 4, 5, 15, 16, 17};
  using Input = double;  // unused

  StateMatrix Phi;
  MeasJacobian H;

  StateVector Predict(const StateVector& x, double /*u*/, double /*dt*/,
                      StateMatrix* Phi_out) const {
    *Phi_out = Phi;
    return Phi * x;
  }
  MeasVector Measure(const StateVector& x, MeasJacobian* H_out) const {
    *H_out = H;
    return H * x;
  }
};
using StructuredEkf = ExtendedKalmanFilter<StructuredLinearModel>;

// The two sides differ only in the order and grouping of the same sums of
// at most 18 products of O(1) entries (and, in the update, in how S = LLᵀ is
// solved for K: column by column against Eigen's LLT; cond(S) ≲ 1e2 here):
// rounding, a few ulps of the largest entry (measured worst 9e-16 of it; the
// propagation comes out bit-identical). 1e-12 of the largest entry leaves a
// margin of 1000; a wrong block (a missing or transposed term) is O(1) off.
constexpr double kStructureTol = 1e-12;

::testing::AssertionResult NearRelativeToLargest(const Eigen::MatrixXd& a,
                                                 const Eigen::MatrixXd& b) {
  const double scale = b.cwiseAbs().maxCoeff();
  const double error = (a - b).cwiseAbs().maxCoeff();
  if (error <= kStructureTol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "max |a − b| = " << error << " > " << kStructureTol << " × " << scale;
}

template <class Matrix>
Matrix Symmetrised(const Matrix& M) {
  return 0.5 * (M + M.transpose());
}

template <int n>
Eigen::Matrix<double, n, n> RandomSpd(std::mt19937& gen) {
  std::normal_distribution<double> z(0, 1);
  Eigen::Matrix<double, n, n> L;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) L(i, j) = z(gen);
  return Symmetrised(
      Eigen::Matrix<double, n, n>(L * L.transpose() / n + Eigen::Matrix<double, n, n>::Identity()));
}

// A random model with the declared structure: Φ's last kC rows [0 I], H zero
// outside the measured states.
StructuredLinearModel RandomStructuredModel(std::mt19937& gen) {
  std::normal_distribution<double> z(0, 1);
  StructuredLinearModel model;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) model.Phi(i, j) = z(gen);
  model.Phi.bottomRows<kC>().setZero();
  model.Phi.bottomRightCorner<kC, kC>().setIdentity();
  model.H.setZero();
  for (int i = 0; i < kM; ++i)
    for (const int j : StructuredLinearModel::kMeasuredStates) model.H(i, j) = z(gen);
  return model;
}

// P⁻ and the Joseph update as doc/model.md writes them, with dense products.
StateMatrix DensePredictedCovariance(const StateMatrix& Phi, const StateMatrix& P,
                                     const StateMatrix& Q) {
  return Symmetrised(StateMatrix(Phi * P * Phi.transpose() + Q));
}

struct DenseUpdate {
  StateVector x;
  StateMatrix P;
};

DenseUpdate DenseJosephUpdate(const StateVector& x, const StateMatrix& P, const MeasJacobian& H,
                              const MeasMatrix& R, const MeasVector& innovation) {
  const MeasMatrix S = Symmetrised(MeasMatrix(H * P * H.transpose() + R));
  const Eigen::Matrix<double, kN, kM> K = S.llt().solve(H * P).transpose();  // P Hᵀ S⁻¹
  const StateMatrix I_KH = StateMatrix::Identity() - K * H;
  return {x + K * innovation,
          Symmetrised(StateMatrix(I_KH * P * I_KH.transpose() + K * R * K.transpose()))};
}

// Predict and Update are called without checking their outcome: a failed
// step leaves the covariance unchanged, which the comparisons catch.

TEST(KalmanFilterStructure, ConstantStatesProductEqualsDensePropagation) {
  std::mt19937 gen(61);
  for (int n = 0; n < 10; ++n) {
    const StructuredLinearModel model = RandomStructuredModel(gen);
    ASSERT_TRUE(StructuredEkf::HasConstantStateRows(model.Phi));
    const StateMatrix P = RandomSpd<kN>(gen), Q = 0.01 * RandomSpd<kN>(gen);
    StructuredEkf ekf(model, StateVector::Zero(), P, Q, RandomSpd<kM>(gen));
    ekf.Predict(0.0, 1e-3);
    EXPECT_TRUE(NearRelativeToLargest(ekf.covariance(), DensePredictedCovariance(model.Phi, P, Q)));
  }
}

TEST(KalmanFilterStructure, MeasuredStatesProductsEqualDenseJosephUpdate) {
  std::mt19937 gen(62);
  std::normal_distribution<double> z(0, 1);
  for (int n = 0; n < 10; ++n) {
    const StructuredLinearModel model = RandomStructuredModel(gen);
    ASSERT_TRUE(StructuredEkf::HasZerosOutsideMeasuredStates(model.H));
    StateVector x;
    MeasVector y;
    for (int k = 0; k < kN; ++k) x(k) = z(gen);
    for (int k = 0; k < kM; ++k) y(k) = z(gen);
    const StateMatrix P = RandomSpd<kN>(gen);
    const MeasMatrix R = RandomSpd<kM>(gen);
    StructuredEkf ekf(model, x, P, StateMatrix::Zero(), R);
    const auto result = ekf.Update(y);
    const DenseUpdate dense = DenseJosephUpdate(x, P, model.H, R, y - model.H * x);
    const MeasMatrix S = model.H * P * model.H.transpose() + R;
    EXPECT_TRUE(NearRelativeToLargest(result.innovation_covariance, Symmetrised(S)));
    EXPECT_TRUE(NearRelativeToLargest(ekf.state(), dense.x));
    EXPECT_TRUE(NearRelativeToLargest(ekf.covariance(), dense.P));
  }
}

TEST(KalmanFilterStructure, DiagonalNoiseJosephUpdateEqualsDenseAndIsExactlySymmetric) {
  // R diagonal (as the platform's always is): K R Kᵀ is formed as
  // (K diag(r)) Kᵀ. Against the dense update; the reduced products compute
  // one triangle and mirror it, so P⁻ and P⁺ come out exactly symmetric
  // without a symmetrisation; and νᵀS⁻¹ν from the Cholesky factor equals the
  // dense solve.
  std::mt19937 gen(65);
  std::normal_distribution<double> z(0, 1);
  std::uniform_real_distribution<double> variance(0.1, 2.0);
  for (int n = 0; n < 10; ++n) {
    const StructuredLinearModel model = RandomStructuredModel(gen);
    StateVector x;
    MeasVector y, r;
    for (int k = 0; k < kN; ++k) x(k) = z(gen);
    for (int k = 0; k < kM; ++k) y(k) = z(gen);
    for (int k = 0; k < kM; ++k) r(k) = variance(gen);
    const MeasMatrix R = r.asDiagonal();
    const StateMatrix P = RandomSpd<kN>(gen), Q = 0.01 * RandomSpd<kN>(gen);
    StructuredEkf ekf(model, x, P, Q, R);
    ASSERT_TRUE(ekf.measurement_noise_is_diagonal());
    ekf.Predict(0.0, 1e-3);
    const StateMatrix P_pred = DensePredictedCovariance(model.Phi, P, Q);
    const StateVector x_pred = model.Phi * x;
    EXPECT_TRUE(NearRelativeToLargest(ekf.covariance(), P_pred));
    EXPECT_TRUE(ekf.covariance() == ekf.covariance().transpose());
    const auto result = ekf.Update(y);
    const MeasVector innovation = y - model.H * x_pred;
    const DenseUpdate dense = DenseJosephUpdate(x_pred, P_pred, model.H, R, innovation);
    EXPECT_TRUE(NearRelativeToLargest(ekf.state(), dense.x));
    EXPECT_TRUE(NearRelativeToLargest(ekf.covariance(), dense.P));
    EXPECT_TRUE(ekf.covariance() == ekf.covariance().transpose());
    const MeasMatrix S = Symmetrised(MeasMatrix(model.H * P_pred * model.H.transpose() + R));
    const double nis = innovation.dot(S.llt().solve(innovation));
    // The same quadratic form by two triangular solves against one of
    // Eigen's; cond(S) ≲ 1e2: a few ulps, within kStructureTol of it.
    EXPECT_NEAR(result.nis, nis, kStructureTol * nis);
  }
  // A full R is not taken as diagonal (it goes through K R).
  std::mt19937 gen_full(66);
  const StructuredEkf full(RandomStructuredModel(gen_full), StateVector::Zero(),
                           RandomSpd<kN>(gen_full), StateMatrix::Zero(), RandomSpd<kM>(gen_full));
  EXPECT_FALSE(full.measurement_noise_is_diagonal());
}

TEST(KalmanFilterStructure, BrokenStructureFallsBackToDenseProducts) {
  // A Φ or H that does not have the declared zeros must be detected and take
  // the dense path: with a reduced product the results would be O(1) off.
  std::mt19937 gen(63);
  StructuredLinearModel model = RandomStructuredModel(gen);
  model.Phi(kN - 1, 0) = 0.5;  // a "constant" state that moves
  model.H(0, 8) = 0.5;         // h reads an unmeasured state
  ASSERT_FALSE(StructuredEkf::HasConstantStateRows(model.Phi));
  ASSERT_FALSE(StructuredEkf::HasZerosOutsideMeasuredStates(model.H));
  const StateMatrix P = RandomSpd<kN>(gen), Q = 0.01 * RandomSpd<kN>(gen);
  const MeasMatrix R = RandomSpd<kM>(gen);
  StructuredEkf ekf(model, StateVector::Zero(), P, Q, R);
  ekf.Predict(0.0, 1e-3);
  const StateMatrix P_pred = DensePredictedCovariance(model.Phi, P, Q);
  EXPECT_TRUE(NearRelativeToLargest(ekf.covariance(), P_pred));
  const MeasVector y = MeasVector::Ones();
  ekf.Update(y);
  const DenseUpdate dense = DenseJosephUpdate(StateVector::Zero(), P_pred, model.H, R, y);
  EXPECT_TRUE(NearRelativeToLargest(ekf.covariance(), dense.P));
}

TEST(KalmanFilterStructure, PlatformFilterTakesTheReducedProductsAndMatchesDense) {
  // The platform's own Φ and H have the structure PlatformFilterModel
  // declares (so its filter takes the reduced products), and give the dense
  // results, at a moving, loaded state with a full random covariance.
  const PlatformModel platform;
  const PlatformFilterModel model(platform);
  std::mt19937 gen(64);
  std::normal_distribution<double> z(0, 1);
  StateVector x = StateVector::Zero();
  x.head<6>() = platform.home();
  for (int k = 6; k < kN; ++k) x(k) = 0.3 * z(gen);
  const Vector6d u = CalcHoverForces(platform, platform.home());
  const StateMatrix P = 1e-4 * RandomSpd<kN>(gen), Q = 1e-8 * RandomSpd<kN>(gen);
  const MeasMatrix R = 1e-6 * RandomSpd<kM>(gen);
  PlatformEkf ekf(model, x, P, Q, R);

  StateMatrix Phi;
  const StateVector x_pred = model.Predict(x, u, 1e-3, &Phi);
  ASSERT_TRUE(PlatformEkf::HasConstantStateRows(Phi));
  ekf.Predict(u, 1e-3);
  const StateMatrix P_pred = DensePredictedCovariance(Phi, P, Q);
  EXPECT_TRUE(NearRelativeToLargest(ekf.covariance(), P_pred));

  MeasJacobian H;
  const MeasVector y_pred = model.Measure(x_pred, &H);
  ASSERT_TRUE(PlatformEkf::HasZerosOutsideMeasuredStates(H));
  const MeasVector y = y_pred + 1e-4 * MeasVector::Ones();
  ekf.Update(y);
  const DenseUpdate dense = DenseJosephUpdate(x_pred, P_pred, H, R, y - y_pred);
  EXPECT_TRUE(NearRelativeToLargest(ekf.state(), dense.x));
  EXPECT_TRUE(NearRelativeToLargest(ekf.covariance(), dense.P));
}

}  // namespace
}  // namespace stewart
