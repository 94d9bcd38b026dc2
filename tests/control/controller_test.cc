#include "stewart/control/controller.h"

#include <limits>

#include <gtest/gtest.h>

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

TEST(Controller, DesignIsThePolePlacementAtTheOperatingPoint) {
  const PlatformModel model;
  const LinearController controller(model, ControllerOptions{});
  const PlantJacobians jac = LinearizeAtOperatingPoint(model);
  const PolePlacement expected = PlacePoles(jac.A, jac.D, {-2.0, -3.0});
  EXPECT_TRUE(MatrixNear(controller.K(), expected.K, 0.0));
  EXPECT_TRUE(MatrixNear(controller.design().K_bar, expected.K_bar, 0.0));
  EXPECT_TRUE(MatrixNear(controller.u0(), CalcHoverForces(model, model.home()), 0.0));
  Vector12d chi_ref = Vector12d::Zero();
  chi_ref.head<6>() = model.home();
  EXPECT_TRUE(MatrixNear(controller.chi_ref(), chi_ref, 0.0));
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
  EXPECT_TRUE(MatrixNear(CalcStateDerivative(model, controller.chi_ref(), u, kPaperForce,
                                             kPaperPoint),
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
  EXPECT_TRUE(MatrixNear(u, controller.u0() + controller.K() * (x_hat.head<12>() -
                                                                 controller.chi_ref()),
                         0.0));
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
  const IntegralDesign expected = DesignIntegralAction(LinearizeAtOperatingPoint(model),
                                                       options.poles, options.integral_pole,
                                                       nullptr);
  EXPECT_TRUE(MatrixNear(controller.K(), expected.K, 0.0));
  EXPECT_TRUE(MatrixNear(*controller.K_integral(), expected.K_integral, 0.0));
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
  EXPECT_TRUE(MatrixNear(u, controller.u0() + controller.K() * (x_hat.head<12>() -
                                                                 controller.chi_ref()) +
                                u_ff + *controller.K_integral() * xi,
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
  // The gain is the pole placement's, bit for bit.
  const PlantJacobians jac = LinearizeAtOperatingPoint(model);
  EXPECT_TRUE(MatrixNear(controller.K(), PlacePoles(jac.A, jac.D, {-2.0, -3.0}).K, 0.0));
}

}  // namespace
}  // namespace stewart
