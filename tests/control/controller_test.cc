#include "stewart/control/controller.h"

#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "eigen_matrix_compare.h"
#include "stewart/model/dynamics.h"
#include "stewart/model/kinematics.h"

namespace stewart {
namespace {

using test::Compare;
using test::MatrixNear;

// B(q̂) u_ff against −[f̂; r̂ × f̂]: one LU solve with cond(B) ≈ 10 on O(10)
// data, residual ≈ 1e-15; the required bound is 1e-12.
constexpr double kSolveTol = 1e-12;

const Vector3d kPaperForce(1.0, -0.5, 7.0);  // N, paper section 6
const Vector3d kPaperPoint(0.1, 0.0, 0.0);   // m

Vector18d Estimate(const Vector6d& q, const Vector6d& q_dot, const Vector3d& f, const Vector3d& r) {
  Vector18d x;
  x << q, q_dot, f, r;
  return x;
}

// How many of `eig` lie within `tol` of the real `pole`.
int CountNear(const Eigen::VectorXcd& eig, double pole, double tol) {
  int n = 0;
  for (Eigen::Index k = 0; k < eig.size(); ++k) n += std::abs(eig(k) - pole) <= tol;
  return n;
}

// The closed loops here are diagonalisable (distinct poles on each axis),
// so their computed eigenvalues are accurate to about eps·cond(V)·‖A + DK‖
// (≲ 1e-12 at the reference platform); 1e-8 is the design's target.
constexpr double kEigenTol = 1e-8;

TEST(Controller, GainPlacesTheRequestedPolesAtTheOperatingPoint) {
  // The controller's K on the plant linearised at home: eig(A + D K) are
  // the requested poles, six times each, for the paper's pair and another.
  const PlatformModel model;
  const PlantJacobians jac = LinearizeAtOperatingPoint(model);
  for (const std::array<double, 2>& poles :
       {std::array<double, 2>{-2.0, -3.0}, std::array<double, 2>{-1.0, -4.5}}) {
    SCOPED_TRACE("poles " + std::to_string(poles[0]) + ", " + std::to_string(poles[1]));
    ControllerOptions options;
    options.poles = poles;
    const LinearController controller(model, options);
    const Matrix12d closed_loop = jac.A + jac.D * controller.K();
    const Eigen::VectorXcd eig = Eigen::EigenSolver<Matrix12d>(closed_loop).eigenvalues();
    EXPECT_EQ(CountNear(eig, poles[0], kEigenTol), 6) << eig.transpose();
    EXPECT_EQ(CountNear(eig, poles[1], kEigenTol), 6) << eig.transpose();
  }
}

TEST(Controller, RegulatesToHomeAtRestUnderTheHoverForces) {
  // χ_ref is home at rest, and u₀ alone holds the nonlinear plant there
  // without load (rounding of O(10) sums).
  const PlatformModel model;
  const LinearController controller(model, ControllerOptions{});
  Vector12d chi_ref = Vector12d::Zero();
  chi_ref.head<6>() = model.home();
  EXPECT_TRUE(MatrixNear(controller.chi_ref(), chi_ref, 0.0));
  constexpr double kEquilibriumTol = 1e-12;
  EXPECT_TRUE(MatrixNear(
      CalcStateDerivative(model, chi_ref, controller.u0(), Vector3d::Zero(), kPaperPoint),
      Vector12d::Zero(), kEquilibriumTol));
  // The default options are the paper's.
  EXPECT_EQ(controller.options().poles[0], -2.0);
  EXPECT_EQ(controller.options().poles[1], -3.0);
  EXPECT_TRUE(controller.options().feedforward);
}

TEST(Controller, ReturnsHoverForcesAtHomeWithoutLoad) {
  const PlatformModel model;
  const LinearController controller(model, ControllerOptions{});
  Vector6d u_ff = Vector6d::Constant(99.0);
  const Vector6d u = controller.Compute(
      Estimate(model.home(), Vector6d::Zero(), Vector3d::Zero(), kPaperPoint), &u_ff);
  // δχ = 0 exactly and the feedforward of a zero force is zero: u = u₀ bit for bit.
  EXPECT_TRUE(MatrixNear(u, controller.u0(), 0.0));
  EXPECT_TRUE(MatrixNear(u_ff, Vector6d::Zero(), 0.0));
}

TEST(Controller, FeedforwardCancelsTheEstimatedWrench) {
  const PlatformModel model;
  const LinearController controller(model, ControllerOptions{});
  Vector6d q_hat;
  q_hat << 0.02, -0.01, 1.03, 0.05, -0.04, 0.1;  // off home: B is taken at q̂, not q₀
  Vector6d q_dot_hat;
  q_dot_hat << 0.1, 0.0, -0.2, 0.0, 0.3, 0.0;
  const Vector18d x_hat = Estimate(q_hat, q_dot_hat, kPaperForce, kPaperPoint);
  Vector6d u_ff;
  const Vector6d u = controller.Compute(x_hat, &u_ff);
  Vector6d wrench;
  wrench << kPaperForce, kPaperPoint.cross(kPaperForce);
  EXPECT_TRUE(MatrixNear(CalcInputMatrix(model, q_hat) * u_ff, -wrench, kSolveTol));
  const Vector12d delta_chi = x_hat.head<12>() - controller.chi_ref();
  EXPECT_TRUE(MatrixNear(u, controller.u0() + controller.K() * delta_chi + u_ff, kSolveTol,
                         Compare::kRelative));
  // Calling without the optional output gives the same forces.
  EXPECT_TRUE(MatrixNear(controller.Compute(x_hat), u, 0.0));
}

TEST(Controller, FeedforwardKeepsHomeAnEquilibriumUnderLoad) {
  const PlatformModel model;
  const LinearController controller(model, ControllerOptions{});
  const Vector6d u = controller.Compute(
      Estimate(model.home(), Vector6d::Zero(), kPaperForce, kPaperPoint), nullptr);
  // With a perfect estimate the legs carry gravity and cancel the load:
  // the nonlinear plant stays at rest at home (rounding of O(10) sums).
  constexpr double kEquilibriumTol = 1e-12;
  EXPECT_TRUE(
      MatrixNear(CalcStateDerivative(model, controller.chi_ref(), u, kPaperForce, kPaperPoint),
                 Vector12d::Zero(), kEquilibriumTol));
}

TEST(Controller, WithoutFeedforwardTheLoadIsIgnored) {
  const PlatformModel model;
  ControllerOptions options;
  options.feedforward = false;
  const LinearController controller(model, options);
  Vector6d q_hat;
  q_hat << 0.01, 0.02, 0.98, -0.03, 0.02, 0.05;
  const Vector18d x_hat = Estimate(q_hat, Vector6d::Zero(), kPaperForce, kPaperPoint);
  Vector6d u_ff = Vector6d::Constant(99.0);
  const Vector6d u = controller.Compute(x_hat, &u_ff);
  EXPECT_TRUE(MatrixNear(u_ff, Vector6d::Zero(), 0.0));
  EXPECT_TRUE(MatrixNear(
      u, controller.u0() + controller.K() * (x_hat.head<12>() - controller.chi_ref()), 0.0));
}

TEST(Controller, RejectsBadPoles) {
  const PlatformModel model;
  ControllerOptions options;
  options.poles = {-1.0, 0.5};
  EXPECT_THROW(options.Validate(), InvalidParameter);
  try {
    const LinearController controller(model, options);
    ADD_FAILURE() << "no exception for a positive pole";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "controller.poles");
    EXPECT_NE(std::string(e.what()).find("got 0.5"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(ControllerOptions{}.Validate());
}

TEST(Controller, IntegralActionAddsTheIntegratorTerm) {
  const PlatformModel model;
  ControllerOptions options;
  options.integral = true;
  LinearController controller(model, options);
  ASSERT_TRUE(controller.K_integral().has_value());
  // The gains on z = [δχ; ξ], ξ̇ = q_ref − q = −δq, written out here: the
  // closed loop's eigenvalues are the two poles and the integral pole, six
  // times each.
  const PlantJacobians jac = LinearizeAtOperatingPoint(model);
  Matrix18d closed_loop = Matrix18d::Zero();
  closed_loop.topLeftCorner<12, 12>() = jac.A + jac.D * controller.K();
  closed_loop.topRightCorner<12, 6>() = jac.D * *controller.K_integral();
  closed_loop.block<6, 6>(12, 0) = -Matrix6d::Identity();
  const Eigen::VectorXcd eig = Eigen::EigenSolver<Matrix18d>(closed_loop).eigenvalues();
  for (const double pole : {options.poles[0], options.poles[1], options.integral_pole}) {
    EXPECT_EQ(CountNear(eig, pole, kEigenTol), 6) << "pole " << pole << ": " << eig.transpose();
  }
  EXPECT_TRUE(MatrixNear(controller.integrator_state(), Vector6d::Zero(), 0.0));  // ξ(0) = 0
  // ξ_{k+1} = ξ_k + Δt (q_ref − q̂), then u gains K_integral ξ.
  Vector6d q_hat = model.home();
  q_hat(2) += 0.01;
  q_hat(4) -= 0.02;
  const double dt = 0.001;
  EXPECT_FALSE(controller.AdvanceIntegrator(model.home(), q_hat, controller.u0(),
                                            std::numeric_limits<double>::infinity(), dt));
  const Vector6d xi = dt * (model.home() - q_hat);
  EXPECT_TRUE(MatrixNear(controller.integrator_state(), xi, 0.0));
  const Vector18d x_hat = Estimate(q_hat, Vector6d::Zero(), kPaperForce, kPaperPoint);
  Vector6d u_ff;
  const Vector6d u = controller.Compute(x_hat, &u_ff);
  EXPECT_TRUE(MatrixNear(u,
                         controller.u0() +
                             controller.K() * (x_hat.head<12>() - controller.chi_ref()) + u_ff +
                             *controller.K_integral() * xi,
                         kSolveTol, Compare::kRelative));
}

TEST(Controller, WithoutIntegralActionNothingChanges) {
  const PlatformModel model;
  LinearController controller(model, ControllerOptions{});
  EXPECT_FALSE(controller.K_integral().has_value());
  EXPECT_FALSE(controller.integral().has_value());
  Vector6d q_hat = model.home();
  q_hat(0) += 0.03;
  EXPECT_FALSE(controller.AdvanceIntegrator(model.home(), q_hat, controller.u0(), 1.0, 0.001));
  EXPECT_TRUE(MatrixNear(controller.integrator_state(), Vector6d::Zero(), 0.0));
}

}  // namespace
}  // namespace stewart
