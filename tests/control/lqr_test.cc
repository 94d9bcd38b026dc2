// The LQR (control/lqr.h) against closed forms, an independent solver and
// the optimality that defines it.
#include "stewart/control/lqr.h"

#include <cmath>
#include <initializer_list>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "stewart/control/controller.h"
#include "stewart/control/pole_placement.h"
#include "stewart/model/linearization.h"
#include "stewart/model/platform_model.h"

namespace stewart {
namespace {

using Eigen::MatrixXd;

// A rows×cols matrix from its entries row by row (the comma initialiser's
// temporaries trip GCC's -Wmaybe-uninitialized at -O1).
MatrixXd Rows(int rows, int cols, std::initializer_list<double> entries) {
  MatrixXd m(rows, cols);
  auto it = entries.begin();
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) m(i, j) = *it++;
  }
  return m;
}

struct DoubleIntegrator {
  MatrixXd A = Rows(2, 2, {0, 1, 0, 0});
  MatrixXd B = Rows(2, 1, {0, 1});
  double q1 = 4, q2 = 3, r = 0.5;
  MatrixXd Q = Rows(2, 2, {4, 0, 0, 3});
  MatrixXd R = MatrixXd::Constant(1, 1, 0.5);
  // ẍ = u: the CARE's (1,1), (1,2), (2,2) entries give p₁₂ = √(q₁ r),
  // p₂₂ = √(r (q₂ + 2 p₁₂)), p₁₁ = p₁₂ p₂₂ / r, and K = −[p₁₂, p₂₂]/r.
  MatrixXd P() const {
    const double p12 = std::sqrt(q1 * r), p22 = std::sqrt(r * (q2 + 2 * p12));
    return Rows(2, 2, {p12 * p22 / r, p12, p12, p22});
  }
  MatrixXd K() const { return -P().row(1) / r; }
};

TEST(Lqr, DoubleIntegratorNewtonKleinmanEqualsTheClosedForm) {
  const DoubleIntegrator s;
  const MatrixXd K0 = Rows(1, 2, {-1, -1});  // s² + s + 1: stable
  const CareSolution sol = SolveCareNewtonKleinman(s.A, s.B, s.Q, s.R, K0);
  // Quadratic convergence to rounding: a few ulps of entries of order 1.
  EXPECT_LE((sol.P - s.P()).norm(), 1e-13 * s.P().norm());
  EXPECT_LE((sol.K - s.K()).norm(), 1e-13 * s.K().norm());
  EXPECT_LE(sol.residual, 1e-12);
}

TEST(Lqr, DoubleIntegratorSignFunctionEqualsTheClosedForm) {
  const DoubleIntegrator s;
  const CareSolution sol = SolveCareSignFunction(s.A, s.B, s.Q, s.R);
  // The sign iteration ends at ~1e-13 relative change; the least-squares
  // solve loses a digit or two more.
  EXPECT_LE((sol.P - s.P()).norm(), 1e-10 * s.P().norm());
  EXPECT_LE((sol.K - s.K()).norm(), 1e-10 * s.K().norm());
}

TEST(Lqr, NewtonKleinmanRejectsAnUnstableStart) {
  const DoubleIntegrator s;
  EXPECT_THROW(SolveCareNewtonKleinman(s.A, s.B, s.Q, s.R, MatrixXd::Zero(1, 2)),
               std::runtime_error);
}

TEST(Lqr, LyapunovSolutionSatisfiesItsEquation) {
  const MatrixXd A = Rows(3, 3, {-1, 2, 0, 0, -3, 1, 0.5, 0, -2});
  const MatrixXd C = Rows(3, 3, {2, 1, 0, 1, 3, 1, 0, 1, 4});
  const MatrixXd X = SolveLyapunov(A, C);
  EXPECT_LE((A.transpose() * X + X * A + C).norm(), 1e-13 * C.norm());
}

struct PlatformLqr {
  PlatformModel model;
  PlantJacobians jac = LinearizeAtOperatingPoint(model);
  PolePlacement pp = PlacePoles(jac.A, jac.D, {-2.0, -3.0});
  LqrWeights weights;
  LqrDesign design = DesignLqr(jac.A, jac.D, weights, pp.K);
  MatrixXd Q() const {
    return Eigen::Map<const Vector12d>(weights.state_weights.data()).asDiagonal();
  }
  MatrixXd R() const {
    return Eigen::Map<const Vector6d>(weights.input_weights.data()).asDiagonal();
  }
};

TEST(Lqr, PlatformPSolvesTheRiccatiEquation) {
  // The CARE written out here from the A, D, Q, R the design was given (R
  // diagonal: R⁻¹ entry by entry), not through the library's residual:
  // Aᵀ P + P A − P D R⁻¹ Dᵀ P + Q = 0 to the bound the solver promises on
  // well-scaled weights, P symmetric and positive definite (the stabilising
  // solution with Q > 0); the residual the design reports within it too.
  const PlatformLqr p;
  const MatrixXd& P = p.design.P;
  Eigen::VectorXd r_inverse(6);
  for (std::size_t i = 0; i < 6; ++i) {
    r_inverse(static_cast<Eigen::Index>(i)) = 1.0 / p.weights.input_weights[i];
  }
  const MatrixXd DtP = p.jac.D.transpose() * P;
  const MatrixXd care = p.jac.A.transpose() * P + P * p.jac.A -
                        DtP.transpose() * r_inverse.asDiagonal() * DtP + p.Q();
  EXPECT_LE(care.norm(), kCareResidualTolerance * p.Q().norm());
  EXPECT_LE(p.design.residual, kCareResidualTolerance * p.Q().norm());
  EXPECT_LE((P - P.transpose()).norm(), 0.0);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(P).eigenvalues().minCoeff(), 0.0);
}

TEST(Lqr, PlatformGainAgreesWithTheSignFunctionSolve) {
  const PlatformLqr p;
  const CareSolution other = SolveCareSignFunction(p.jac.A, p.jac.D, p.Q(), p.R());
  // Two unrelated algorithms on a 12-state problem (cond(P) ~ 1e2): agreement
  // to ~1e-10 relative is rounding; 1e-8 leaves margin.
  EXPECT_LE((other.P - p.design.P).norm(), 1e-8 * p.design.P.norm());
  EXPECT_LE((other.K - p.design.K).norm(), 1e-8 * p.design.K.norm());
  // K = −R⁻¹ Dᵀ P.
  const MatrixXd K = -p.R().inverse() * p.jac.D.transpose() * p.design.P;
  EXPECT_LE((K - p.design.K).norm(), 1e-12 * K.norm());
}

TEST(Lqr, BadlyScaledWeightsAreSolvedAndAgreeWithTheSignFunctionSolve) {
  // R = 1e4·I against Q = I: ‖PA‖ is ~1e8·‖Q‖, so rounding alone leaves a
  // residual far above 1e-9·‖Q‖ (SciPy's solve_continuous_are leaves ~3e-5
  // here); DesignLqr must accept it, judged against the size of its terms.
  PlatformModel model;
  const PlantJacobians jac = LinearizeAtOperatingPoint(model);
  const PolePlacement pp = PlacePoles(jac.A, jac.D, {-2.0, -3.0});
  LqrWeights weights;
  weights.state_weights.fill(1.0);
  weights.input_weights.fill(1e4);
  const LqrDesign design = DesignLqr(jac.A, jac.D, weights, pp.K);
  const MatrixXd Q = MatrixXd::Identity(12, 12), R = 1e4 * MatrixXd::Identity(6, 6);
  const double scale = Q.norm() + (jac.A.transpose() * design.P + design.P * jac.A).norm();
  EXPECT_GT(design.residual, kCareResidualTolerance * Q.norm());  // the case the guard is for
  EXPECT_LE(design.residual, kCareResidualTolerance * scale);
  const CareSolution other = SolveCareSignFunction(jac.A, jac.D, Q, R);
  // Two unrelated algorithms, cond(P) large with this scaling: 1e-6 relative.
  EXPECT_LE((other.P - design.P).norm(), 1e-6 * design.P.norm());
  EXPECT_LT(Eigen::EigenSolver<Matrix12d>(jac.A + jac.D * design.K).eigenvalues().real().maxCoeff(),
            0.0);
}

TEST(Lqr, PlatformClosedLoopIsStableAndCheaperThanPolePlacement) {
  const PlatformLqr p;
  const Eigen::VectorXcd eig =
      Eigen::EigenSolver<Matrix12d>(p.jac.A + p.jac.D * p.design.K).eigenvalues();
  EXPECT_LT(eig.real().maxCoeff(), 0.0);
  // The cost of δu = K δχ from δχ₀ is δχ₀ᵀ P_K δχ₀ with P_K the solution of
  // (A+DK)ᵀ P_K + P_K (A+DK) + Q + Kᵀ R K = 0; the LQR gain is optimal, so
  // P_pp − P_lqr is positive semidefinite for the pole-placement gain.
  const Matrix12d Acl = p.jac.A + p.jac.D * p.pp.K;
  const MatrixXd P_pp = SolveLyapunov(Acl, p.Q() + p.pp.K.transpose() * p.R() * p.pp.K);
  const Eigen::SelfAdjointEigenSolver<MatrixXd> diff(0.5 * (P_pp + P_pp.transpose()) - p.design.P);
  EXPECT_GE(diff.eigenvalues().minCoeff(), -1e-9 * p.design.P.norm());
  EXPECT_GT(diff.eigenvalues().maxCoeff(), 1e-3 * p.design.P.norm());  // strictly better somewhere
}

TEST(Lqr, ControllerUsesTheLqrGain) {
  const PlatformLqr p;
  ControllerOptions options;
  options.kind = ControllerOptions::Kind::kLqr;
  const LinearController controller(p.model, options);
  ASSERT_TRUE(controller.lqr().has_value());
  EXPECT_LE((controller.K() - p.design.K).norm(), 0.0);
  // Pole placement stays the default.
  const LinearController paper(p.model, ControllerOptions{});
  EXPECT_FALSE(paper.lqr().has_value());
  EXPECT_LE((paper.K() - p.pp.K).norm(), 0.0);
}

TEST(Lqr, BadWeightsAreRejected) {
  LqrWeights w;
  w.state_weights[2] = 0;  // a pose weight
  EXPECT_THROW(w.Validate(), InvalidParameter);
  w = LqrWeights{};
  w.state_weights[7] = -1;
  EXPECT_THROW(w.Validate(), InvalidParameter);
  w = LqrWeights{};
  w.state_weights[7] = 0;  // a velocity weight may be zero
  EXPECT_NO_THROW(w.Validate());
  w.input_weights[5] = 0;
  try {
    w.Validate();
    FAIL();
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "controller.lqr.input_weights[5]");
  }
}

}  // namespace
}  // namespace stewart
