#include "stewart/control/pole_placement.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "eigen_matrix_compare.h"
#include "stewart/model/dynamics.h"
#include "stewart/model/linearization.h"

namespace stewart {
namespace {

using test::Compare;
using test::MatrixNear;

// The closed loop is diagonalisable (distinct poles in every 2×2 block), so
// its eigenvalues are as accurate as eps·cond(T)·|A + DK| ≈ 1e-13; the
// required 1e-8 leaves a wide margin even for the multiplicity-6 clusters.
constexpr double kEigenTol = 1e-8;
// D̄ = T D is 0 / e_iᵀ up to rounding of 12-term dot products of O(1)
// entries of M⁻¹ and D: ≈ 1e-16, bound 1e-10.
constexpr double kStructureTol = 1e-10;
// Ā + D̄ K̄ against the companion target, relative to entries up to
// λ₁λ₂ = 120: the solve with D̄'s second rows is exact to a few ulps.
constexpr double kCompanionTol = 1e-10;
// Static responses: one 12×12 solve with cond(A + DK) ≈ 1e2 on O(1) data,
// errors ≈ 1e-15; the required bound is 1e-12.
constexpr double kStaticTol = 1e-12;

const std::array<double, 2> kPaperPoles{-2.0, -3.0};

struct Linearized {
  PlatformModel model;
  OperatingPoint op;
  PlantJacobians jac;
};

Linearized MakeLinearized() {
  Linearized l;
  l.op = CalcOperatingPoint(l.model);
  l.jac = LinearizeAtOperatingPoint(l.model);
  return l;
}

int CountNear(const Eigen::Matrix<std::complex<double>, 12, 1>& eig, double pole, double tol) {
  int n = 0;
  for (int k = 0; k < 12; ++k) n += std::abs(eig(k) - std::complex<double>(pole, 0.0)) <= tol;
  return n;
}

TEST(PolePlacement, ControllableWithAllIndicesTwoAtHome) {
  const Linearized l = MakeLinearized();
  const ControllabilityReport report = AnalyzeControllability(l.jac.A, l.jac.D);
  EXPECT_EQ(report.rank, 12);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(report.indices[i], 2) << "input " << i;
  // Rank 12 is reached by [D AD], so no A²D block is formed.
  ASSERT_EQ(report.singular_values.size(), 12);
  EXPECT_DOUBLE_EQ(report.tolerance, kControllabilityRankTolerance * report.singular_values(0));
  // The smallest singular value is far above the threshold (0.41 vs 2.3e-9).
  EXPECT_GT(report.singular_values(11), 1e6 * report.tolerance);
  EXPECT_GT(report.singular_values(11), 0.1 * report.singular_values(0));
}

TEST(PolePlacement, EigenvaluesEqualRequestedPoles) {
  const Linearized l = MakeLinearized();
  const std::vector<std::array<double, 2>> pole_pairs{
      kPaperPoles, {-1.0, -4.0}, {-5.0, -6.5}, {-10.0, -12.0}};
  for (const auto& poles : pole_pairs) {
    SCOPED_TRACE("poles (" + std::to_string(poles[0]) + ", " + std::to_string(poles[1]) + ")");
    const PolePlacement design = PlacePoles(l.jac.A, l.jac.D, poles);
    // Independently of the stored eigenvalues, recompute eig(A + DK).
    const Eigen::Matrix<std::complex<double>, 12, 1> eig =
        Eigen::EigenSolver<Matrix12d>(l.jac.A + l.jac.D * design.K).eigenvalues();
    EXPECT_EQ(CountNear(eig, poles[0], kEigenTol), 6);
    EXPECT_EQ(CountNear(eig, poles[1], kEigenTol), 6);
    EXPECT_EQ(CountNear(design.closed_loop_eigenvalues, poles[0], kEigenTol), 6);
    EXPECT_EQ(CountNear(design.closed_loop_eigenvalues, poles[1], kEigenTol), 6);
  }
}

TEST(PolePlacement, CanonicalFormStructure) {
  const Linearized l = MakeLinearized();
  const PolePlacement design = PlacePoles(l.jac.A, l.jac.D, {-10.0, -12.0});
  const CanonicalForm& cf = design.canonical;
  EXPECT_TRUE(MatrixNear(cf.M * cf.M_inv, Matrix12d::Identity(), kStructureTol));
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(MatrixNear(cf.M.col(2 * i), l.jac.D.col(i), 0.0));
    EXPECT_TRUE(MatrixNear(cf.M.col(2 * i + 1), l.jac.A * l.jac.D.col(i), 0.0));
    EXPECT_TRUE(MatrixNear(cf.T.row(2 * i), cf.M_inv.row(2 * i + 1), 0.0));
    EXPECT_TRUE(MatrixNear(cf.T.row(2 * i + 1), cf.M_inv.row(2 * i + 1) * l.jac.A, 0.0));
  }
  // Ā = T A T⁻¹ ⇔ Ā T = T A.
  EXPECT_TRUE(MatrixNear(cf.A_bar * cf.T, cf.T * l.jac.A, kStructureTol, Compare::kRelative));
  EXPECT_TRUE(MatrixNear(cf.D_bar, cf.T * l.jac.D, 0.0));

  Matrix12x6d D_expected = Matrix12x6d::Zero();
  for (int i = 0; i < 6; ++i) D_expected(2 * i + 1, i) = 1.0;
  EXPECT_TRUE(MatrixNear(cf.D_bar, D_expected, kStructureTol));
  for (int i = 0; i < 6; ++i) {
    // First row of every block of Ā: ż_i1 = z_i2.
    EXPECT_TRUE(
        MatrixNear(cf.A_bar.row(2 * i), Matrix12d::Identity().row(2 * i + 1), kStructureTol));
  }

  // Ā + D̄K̄: block diagonal, each block [0 1; −λ₁λ₂ λ₁+λ₂] = [0 1; −120 −22].
  Matrix12d target = Matrix12d::Zero();
  for (int i = 0; i < 6; ++i) {
    target.block<2, 2>(2 * i, 2 * i) << 0.0, 1.0, -120.0, -22.0;
  }
  EXPECT_TRUE(
      MatrixNear(cf.A_bar + cf.D_bar * design.K_bar, target, kCompanionTol, Compare::kRelative));
  EXPECT_TRUE(MatrixNear(design.K, design.K_bar * cf.T, 0.0));
}

TEST(PolePlacement, StaticResponseToUnitForceInZ) {
  const Linearized l = MakeLinearized();
  const PolePlacement design = PlacePoles(l.jac.A, l.jac.D, kPaperPoles);
  const Matrix12d A_cl = l.jac.A + l.jac.D * design.K;
  // ∂χ̇/∂f e_z: the force enters only the ṫ rows, as e_z / m.
  Vector12d b = Vector12d::Zero();
  b(state::kVelocity + 2) = 1.0 / l.model.mass();
  const Vector12d delta_chi = A_cl.fullPivLu().solve(-b);
  // Each axis obeys q̈ + 5q̇ + 6q = wrench/inertia: δz = 1/(6m), nothing else moves.
  Vector12d expected = Vector12d::Zero();
  expected(state::kPosition + 2) = 1.0 / (6.0 * l.model.mass());
  EXPECT_NEAR(delta_chi(state::kPosition + 2), 1.0 / (6.0 * l.model.mass()), kStaticTol);
  EXPECT_TRUE(MatrixNear(delta_chi, expected, kStaticTol));
}

TEST(PolePlacement, StaticResponseToPaperLoad) {
  const Linearized l = MakeLinearized();
  const PolePlacement design = PlacePoles(l.jac.A, l.jac.D, kPaperPoles);
  const Matrix12d A_cl = l.jac.A + l.jac.D * design.K;
  const Vector3d f(1.0, -0.5, 7.0);  // N, paper section 6
  const Vector3d r(0.1, 0.0, 0.0);   // m
  // The load's effect on χ̇ at the operating point: f/m on ṫ, I⁻¹ (r × f) on ω.
  Vector12d b = Vector12d::Zero();
  b.segment<3>(state::kVelocity) = f / l.model.mass();
  b.segment<3>(state::kAngularVelocity) = l.model.I_P_inv() * r.cross(f);
  // Cross-check against the nonlinear model: the unloaded χ̇ is zero at hover.
  EXPECT_TRUE(MatrixNear(CalcStateDerivative(l.model, l.op.chi0, l.op.u0, f, r), b, kStaticTol));
  const Vector12d delta_chi = A_cl.fullPivLu().solve(-b);
  const Vector3d moment = r.cross(f);  // (0, −0.7, −0.05) N·m
  const double m = l.model.mass();
  EXPECT_NEAR(delta_chi(state::kPosition + 0), f.x() / (6 * m), kStaticTol);
  EXPECT_NEAR(delta_chi(state::kPosition + 1), f.y() / (6 * m), kStaticTol);
  EXPECT_NEAR(delta_chi(state::kPosition + 2), f.z() / (6 * m), kStaticTol);
  EXPECT_NEAR(delta_chi(state::kAngle + 0), 0.0, kStaticTol);
  EXPECT_NEAR(delta_chi(state::kAngle + 1), moment.y() / (6 * l.model.I_P()(1, 1)), kStaticTol);
  EXPECT_NEAR(delta_chi(state::kAngle + 2), moment.z() / (6 * l.model.I_P()(2, 2)), kStaticTol);
  EXPECT_NEAR(delta_chi(state::kAngle + 1), -0.7 / (6 * 0.28), kStaticTol);
  EXPECT_TRUE(MatrixNear(delta_chi.tail<6>(), Vector6d::Zero(), kStaticTol));
}

// Expects PlacePoles to reject `poles` with InvalidParameter showing `shown`.
void ExpectRejected(const std::array<double, 2>& poles, const std::string& shown) {
  const Linearized l = MakeLinearized();
  try {
    PlacePoles(l.jac.A, l.jac.D, poles);
    ADD_FAILURE() << "no exception for pole " << shown;
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "controller.poles");
    const std::string what = e.what();
    EXPECT_NE(what.find("controller.poles"), std::string::npos) << what;
    EXPECT_NE(what.find("got " + shown), std::string::npos) << what;
  }
}

TEST(PolePlacement, RejectsPolesThatAreNotStrictlyNegativeAndFinite) {
  ExpectRejected({-2.0, 0.0}, "0");
  ExpectRejected({-2.0, 1.0}, "1");
  ExpectRejected({std::numeric_limits<double>::quiet_NaN(), -3.0}, "nan");
  ExpectRejected({-2.0, -std::numeric_limits<double>::infinity()}, "-inf");
}

// PlacePoles' message for an unsuitable pair, or a failure if it accepts it.
std::string PlacePolesError(const Matrix12d& A, const Matrix12x6d& D) {
  try {
    PlacePoles(A, D, kPaperPoles);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "PlacePoles accepted the pair";
  return "";
}

TEST(PolePlacement, RejectsPairWithoutAllIndicesTwo) {
  const Linearized l = MakeLinearized();
  Matrix12x6d D = l.jac.D;
  D.col(5).setZero();  // leg 6 cut: its force reaches nothing
  // Still controllable, through the gravity stiffness ∂(B u₀)/∂q that
  // couples the other legs' inputs into the missing direction, but input 1
  // now needs index 4: the canonical form with 2×2 blocks does not exist.
  const ControllabilityReport report = AnalyzeControllability(l.jac.A, D);
  EXPECT_EQ(report.rank, 12);
  EXPECT_EQ(report.indices, (std::array<int, 6>{4, 2, 2, 2, 2, 0}));
  const std::string what = PlacePolesError(l.jac.A, D);
  EXPECT_NE(what.find("rank 12 of 12"), std::string::npos) << what;
  EXPECT_NE(what.find("indices (4, 2, 2, 2, 2, 0)"), std::string::npos) << what;
  EXPECT_THROW(CalcCanonicalForm(l.jac.A, D), std::runtime_error);
}

TEST(PolePlacement, RejectsUncontrollablePair) {
  const Linearized l = MakeLinearized();
  // Without the gravity stiffness the plant is six double integrators; with
  // one input gone, one of them (two states) cannot be reached.
  Matrix12d A = l.jac.A;
  A.bottomLeftCorner<6, 6>().setZero();
  Matrix12x6d D = l.jac.D;
  D.col(5).setZero();
  const ControllabilityReport report = AnalyzeControllability(A, D);
  EXPECT_EQ(report.rank, 10);
  EXPECT_EQ(report.indices, (std::array<int, 6>{2, 2, 2, 2, 2, 0}));
  // The two spurious singular values (≈ 5e-17) lie far below the threshold,
  // the ten structural ones (≥ 0.41) far above.
  ASSERT_EQ(report.singular_values.size(), 12);
  EXPECT_GT(report.singular_values(9), 1e6 * report.tolerance);
  EXPECT_LT(report.singular_values(10), 1e-6 * report.tolerance);
  const std::string what = PlacePolesError(A, D);
  EXPECT_NE(what.find("rank 10 of 12"), std::string::npos) << what;
  EXPECT_NE(what.find("indices (2, 2, 2, 2, 2, 0)"), std::string::npos) << what;

  // No input at all: rank 0, every index 0.
  const ControllabilityReport none = AnalyzeControllability(l.jac.A, Matrix12x6d::Zero());
  EXPECT_EQ(none.rank, 0);
  EXPECT_EQ(none.indices, (std::array<int, 6>{0, 0, 0, 0, 0, 0}));
}

}  // namespace
}  // namespace stewart
