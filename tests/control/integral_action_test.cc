// Integral action (control/integral_action.h): the augmented plant, the pole
// placement with indices 3, the LQI against an independent Riccati solve,
// and the conditional integration of the discretised integrator.
#include "stewart/control/integral_action.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "eigen_matrix_compare.h"
#include "stewart/control/controller.h"
#include "stewart/model/linearization.h"
#include "stewart/model/platform_model.h"

namespace stewart {
namespace {

using Eigen::MatrixXd;
using test::Compare;
using test::MatrixNear;

// The closed loop is diagonalisable (three distinct poles per 3×3 block), so
// eig(A + DK) is accurate to about eps·cond(V)·‖A + DK‖; measured ≲ 1e-12 at
// the reference platform. The required 1e-8 is the target of the design.
constexpr double kEigenTol = 1e-8;
// D̄ = T D and Ā's shift rows are exact up to rounding of 18-term dot
// products of O(1)…O(10²) entries: ≈ 1e-14, bound 1e-10.
constexpr double kStructureTol = 1e-10;

struct Plant {
  PlatformModel model;
  PlantJacobians jac = LinearizeAtOperatingPoint(model);
  IntegralPlant aug = AugmentWithIntegrator(jac);
};

// How many of `eig` lie within `tol` of the real `pole`; *worst (when
// non-null) is raised to the distance of the sixth nearest.
int CountNear(const Eigen::VectorXcd& eig, double pole, double tol, double* worst = nullptr) {
  std::vector<double> d;
  for (Eigen::Index k = 0; k < eig.size(); ++k) d.push_back(std::abs(eig(k) - pole));
  std::sort(d.begin(), d.end());
  if (worst != nullptr) *worst = std::max(*worst, d[5]);
  int n = 0;
  for (double v : d) n += v <= tol;
  return n;
}

TEST(IntegralAction, AugmentedPlantHasTheIntegratorRows) {
  const Plant p;
  EXPECT_TRUE(MatrixNear(p.aug.A.topLeftCorner<12, 12>(), p.jac.A, 0.0));
  EXPECT_TRUE(MatrixNear(p.aug.A.topRightCorner<12, 6>(), Mat<double, 12, 6>::Zero(), 0.0));
  // ξ̇ = q_ref − q: −I on the pose, nothing on the twist or on ξ.
  EXPECT_TRUE(MatrixNear(p.aug.A.block<6, 6>(12, 0), -Matrix6d::Identity(), 0.0));
  EXPECT_TRUE(MatrixNear(p.aug.A.bottomRightCorner<6, 12>(), Mat<double, 6, 12>::Zero(), 0.0));
  EXPECT_TRUE(MatrixNear(p.aug.D.topRows<12>(), p.jac.D, 0.0));
  EXPECT_TRUE(MatrixNear(p.aug.D.bottomRows<6>(), Matrix6d::Zero(), 0.0));
}

TEST(IntegralAction, EigenvaluesAreTheThreePolesSixTimesEach) {
  const Plant p;
  const std::vector<std::array<double, 3>> cases{{-2.0, -3.0, kDefaultIntegralPole},
                                                 {-2.0, -3.0, -1.0},
                                                 {-2.0, -3.0, -4.0},
                                                 {-1.0, -4.0, -0.5},
                                                 {-5.0, -6.5, -2.0},
                                                 {-3.0, -3.0, -1.5}};  // the last: λ₁ = λ₂, allowed
  double worst = 0;
  for (const auto& poles : cases) {
    SCOPED_TRACE("poles " + std::to_string(poles[0]) + ", " + std::to_string(poles[1]) + ", " +
                 std::to_string(poles[2]));
    const IntegralDesign d = DesignIntegralAction(p.jac, {poles[0], poles[1]}, poles[2], nullptr);
    // Recomputed from the 18×18 closed loop, independently of the stored ones.
    Mat<double, 6, 18> K;
    K << d.K, d.K_integral;
    const Matrix18d A_cl = p.aug.A + p.aug.D * K;
    EXPECT_TRUE(MatrixNear(d.closed_loop_A, A_cl, 0.0));
    const Eigen::VectorXcd eig = Eigen::EigenSolver<Matrix18d>(A_cl).eigenvalues();
    const bool repeated = poles[0] == poles[1];
    // A double root (λ₁ = λ₂) is a 2×2 Jordan block per axis: its computed
    // eigenvalues split by ~√(eps·‖A‖) ≈ 1e-7, so only the simple pole is
    // held to kEigenTol there.
    for (int k = repeated ? 2 : 0; k < 3; ++k) {
      EXPECT_EQ(CountNear(eig, poles[k], kEigenTol, &worst), 6) << "pole " << poles[k];
    }
    EXPECT_EQ(eig.size(), 18);
  }
  RecordProperty("worst_eigenvalue_error", std::to_string(worst));
  std::printf("largest eigenvalue error over the distinct-pole cases: %.3g 1/s\n", worst);
}

TEST(IntegralAction, EigenvaluesAtTheSeparationBound) {
  const Plant p;
  // λ₃ just kMinIntegralPoleSeparation from λ₁ = −2: still within 1e-8.
  const double lambda3 = -2.0 - 2.0 * kMinIntegralPoleSeparation * (1 + 1e-9);
  EXPECT_NO_THROW(ValidateIntegralPole({-2.0, -3.0}, lambda3));
  const IntegralDesign d = DesignIntegralAction(p.jac, {-2.0, -3.0}, lambda3, nullptr);
  const Eigen::VectorXcd eig = Eigen::EigenSolver<Matrix18d>(d.closed_loop_A).eigenvalues();
  double worst = 0;
  EXPECT_EQ(CountNear(eig, -2.0, kEigenTol, &worst), 6);
  EXPECT_EQ(CountNear(eig, lambda3, kEigenTol, &worst), 6);
  EXPECT_EQ(CountNear(eig, -3.0, kEigenTol, &worst), 6);
  std::printf("largest eigenvalue error at 1 %% separation: %.3g 1/s\n", worst);
}

TEST(IntegralAction, CanonicalFormWithIndicesThree) {
  const Plant p;
  const IntegralDesign d = DesignIntegralAction(p.jac, {-2.0, -3.0}, -1.0, nullptr);
  const CanonicalFormOf<3>& cf = d.placement.canonical;
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(MatrixNear(cf.M.col(3 * i), p.aug.D.col(i), 0.0));
    EXPECT_TRUE(MatrixNear(cf.M.col(3 * i + 2), p.aug.A * p.aug.A * p.aug.D.col(i), kStructureTol,
                           Compare::kRelative));
    EXPECT_TRUE(MatrixNear(cf.T.row(3 * i), cf.M_inv.row(3 * i + 2), 0.0));
  }
  Matrix18x6d D_expected = Matrix18x6d::Zero();
  for (int i = 0; i < 6; ++i) D_expected(3 * i + 2, i) = 1.0;
  EXPECT_TRUE(MatrixNear(cf.D_bar, D_expected, kStructureTol));
  // Ā + D̄K̄: block diagonal, each block the companion matrix of
  // (s + 1)(s + 2)(s + 3) = s³ + 6 s² + 11 s + 6.
  Matrix18d target = Matrix18d::Zero();
  for (int i = 0; i < 6; ++i) {
    target.block<3, 3>(3 * i, 3 * i) << 0, 1, 0, 0, 0, 1, -6, -11, -6;
  }
  EXPECT_TRUE(MatrixNear(cf.A_bar + cf.D_bar * d.placement.K_bar, target, kStructureTol,
                         Compare::kRelative));
}

TEST(IntegralAction, ConstantDisturbanceLeavesNoPoseError) {
  const Plant p;
  const IntegralDesign d = DesignIntegralAction(p.jac, {-2.0, -3.0}, -1.0, nullptr);
  // The paper's load as a constant wrench on the linear closed loop:
  // 0 = A_cl z + b has δq = 0 and δq̇ = 0 (the integrator carries the load);
  // without the integrator the pose settles at the static sag.
  const double m = p.model.mass();
  Vector18d b = Vector18d::Zero();
  b.segment<3>(state::kVelocity) = Vector3d(1.0, -0.5, 7.0) / m;
  b.segment<3>(state::kAngularVelocity) =
      p.model.I_P_inv() * Vector3d(0.1, 0, 0).cross(Vector3d(1.0, -0.5, 7.0));
  const Vector18d z = d.closed_loop_A.fullPivLu().solve(-b);
  // One 18×18 solve with cond ≈ 1e3 on O(1) data.
  constexpr double kStaticTol = 1e-11;
  EXPECT_TRUE(MatrixNear(z.head<12>(), Vector12d::Zero(), kStaticTol));
  EXPECT_GT(z.tail<6>().norm(), 0.1);  // ξ holds the load
  const PolePlacement pp = PlacePoles(p.jac.A, p.jac.D, {-2.0, -3.0});
  const Vector12d sag = (p.jac.A + p.jac.D * pp.K).fullPivLu().solve(-b.head<12>());
  EXPECT_NEAR(sag(state::kPosition + 2), 7.0 / (6 * m), kStaticTol);
}

// Expects ValidateIntegralPole to reject `lambda3` with a message showing `shown`.
void ExpectRejected(double lambda3, const std::string& shown) {
  try {
    ValidateIntegralPole({-2.0, -3.0}, lambda3);
    ADD_FAILURE() << "no exception for integral pole " << shown;
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "controller.integral_pole");
    EXPECT_NE(std::string(e.what()).find("got " + shown), std::string::npos) << e.what();
  }
}

TEST(IntegralAction, RejectsBadIntegralPoles) {
  ExpectRejected(0.5, "0.5");
  ExpectRejected(0.0, "0");
  ExpectRejected(std::numeric_limits<double>::quiet_NaN(), "nan");
  ExpectRejected(-std::numeric_limits<double>::infinity(), "-inf");
  ExpectRejected(-2.0, "-2");      // repeated
  ExpectRejected(-3.01, "-3.01");  // within 1 % of −3
  EXPECT_NO_THROW(ValidateIntegralPole({-2.0, -3.0}, -2.5));
  EXPECT_NO_THROW(ValidateIntegralPole({-2.0, -3.0}, kDefaultIntegralPole));
  // Through the options, only with integral action on.
  ControllerOptions options;
  options.integral_pole = -2.0;
  EXPECT_NO_THROW(options.Validate());
  options.integral = true;
  EXPECT_THROW(options.Validate(), InvalidParameter);
}

TEST(Lqi, AgreesWithTheSignFunctionSolveAndBeatsThePolePlacement) {
  const Plant p;
  LqrWeights weights;
  const IntegralDesign d = DesignIntegralAction(p.jac, {-2.0, -3.0}, -1.0, &weights);
  ASSERT_TRUE(d.lqi.has_value());
  Vector18d q;
  q << Eigen::Map<const Vector12d>(weights.state_weights.data()),
      Eigen::Map<const Vector6d>(weights.integral_weights.data());
  const MatrixXd Q = q.asDiagonal();
  const MatrixXd R = Eigen::Map<const Vector6d>(weights.input_weights.data()).asDiagonal();
  const MatrixXd A = p.aug.A, D = p.aug.D;
  // The residual, recomputed here, within the design's bound on ‖Q‖.
  const double residual = CareResidual(A, D, Q, R, d.lqi->P);
  EXPECT_LE(residual, kCareResidualTolerance * Q.norm());
  std::printf("LQI residual %.3g (‖Q‖ %.3g), %d Newton-Kleinman iterations\n", residual, Q.norm(),
              d.lqi->iterations);
  // An unrelated algorithm on the 18-state problem: the sign iteration stops
  // at 1e-13 relative change and its least-squares solve loses a digit or
  // two more, times cond(P) ≈ 1e3 here; 1e-8 relative leaves margin.
  const CareSolution other = SolveCareSignFunction(A, D, Q, R);
  std::printf("‖P_sign − P_NK‖/‖P‖ = %.3g, sign-function residual %.3g\n",
              (other.P - d.lqi->P).norm() / d.lqi->P.norm(), other.residual);
  EXPECT_LE((other.P - d.lqi->P).norm(), 1e-8 * d.lqi->P.norm());
  EXPECT_LE((other.K - d.lqi->K).norm(), 1e-8 * d.lqi->K.norm());
  // The gain in use is the LQI's, split into its δχ and ξ parts.
  EXPECT_TRUE(MatrixNear(d.K, d.lqi->K.leftCols<12>(), 0.0));
  EXPECT_TRUE(MatrixNear(d.K_integral, d.lqi->K.rightCols<6>(), 0.0));
  EXPECT_LT(Eigen::EigenSolver<Matrix18d>(d.closed_loop_A).eigenvalues().real().maxCoeff(), 0.0);
  // Optimality: the pole-placement gain's cost matrix exceeds P.
  const Mat<double, 6, 18> Kpp = d.placement.K;
  const MatrixXd P_pp = SolveLyapunov(A + D * Kpp, Q + Kpp.transpose() * R * Kpp);
  const Eigen::SelfAdjointEigenSolver<MatrixXd> diff(0.5 * (P_pp + P_pp.transpose()) - d.lqi->P);
  EXPECT_GE(diff.eigenvalues().minCoeff(), -1e-9 * d.lqi->P.norm());
}

TEST(Lqi, BadIntegralWeightsAreRejected) {
  LqrWeights w;
  w.integral_weights[4] = 0;
  try {
    w.ValidateIntegralWeights();
    ADD_FAILURE() << "no exception for a zero integral weight";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "controller.lqr.integral_weights[4]");
  }
  w.integral_weights[4] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(w.ValidateIntegralWeights(), InvalidParameter);
  ControllerOptions options;
  options.kind = ControllerOptions::Kind::kLqr;
  options.lqr.integral_weights[0] = -1;
  EXPECT_NO_THROW(options.Validate());  // unused without integral action
  options.integral = true;
  EXPECT_THROW(options.Validate(), InvalidParameter);
}

TEST(IntegratorStep, IntegratesTheErrorAtTheSamplePeriod) {
  const Matrix6d Ki = 10 * Matrix6d::Identity();
  Vector6d xi, e, u;
  xi << 1, 2, 3, 4, 5, 6;
  e << 0.1, -0.2, 0.3, -0.4, 0.5, -0.6;
  u = Vector6d::Constant(3.0);
  bool held = true;
  const Vector6d next = NextIntegratorState(xi, e, Ki, u, 5.0, 0.001, true, &held);
  EXPECT_FALSE(held);
  EXPECT_TRUE(MatrixNear(next, xi + 0.001 * e, 0.0));
}

TEST(IntegratorStep, HoldsOnlyWhileTheStepDeepensASaturatedLeg) {
  const Matrix6d Ki = 10 * Matrix6d::Identity();
  const Vector6d xi = Vector6d::Zero();
  Vector6d e = Vector6d::Zero();
  Vector6d u = Vector6d::Constant(3.0);
  u(2) = 7.0;  // leg 3 above the limit 5
  bool held = false;
  e(2) = 0.1;  // pushes leg 3 further up: held
  EXPECT_TRUE(MatrixNear(NextIntegratorState(xi, e, Ki, u, 5.0, 0.001, true, &held), xi, 0.0));
  EXPECT_TRUE(held);
  e(2) = -0.1;  // relieves it: integrated
  EXPECT_TRUE(
      MatrixNear(NextIntegratorState(xi, e, Ki, u, 5.0, 0.001, true, &held), xi + 0.001 * e, 0.0));
  EXPECT_FALSE(held);
  u(2) = -7.0;  // saturated below: now the negative step deepens it
  NextIntegratorState(xi, e, Ki, u, 5.0, 0.001, true, &held);
  EXPECT_TRUE(held);
  // Without the scheme it integrates regardless.
  EXPECT_TRUE(
      MatrixNear(NextIntegratorState(xi, e, Ki, u, 5.0, 0.001, false, &held), xi + 0.001 * e, 0.0));
  EXPECT_FALSE(held);
  // No limit (+∞): never saturated.
  NextIntegratorState(xi, e, Ki, u, std::numeric_limits<double>::infinity(), 0.001, true, &held);
  EXPECT_FALSE(held);
}

}  // namespace
}  // namespace stewart
