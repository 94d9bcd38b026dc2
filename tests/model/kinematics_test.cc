#include "stewart/model/kinematics.h"

#include <random>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "eigen_matrix_compare.h"
#include "finite_difference.h"
#include "stewart/model/dynamics.h"

namespace stewart {
namespace {

using test::CentralDifferenceJacobian;
using test::MatrixNear;

// Rotation products of unit-norm factors: rounding only, a few ulps per entry.
constexpr double kRoundoff = 1e-14;

Vector6d RandomPose(std::mt19937& gen, double dt = 0.2, double dth = 0.3) {
  std::uniform_real_distribution<double> ut(-dt, dt), uth(-dth, dth);
  const PlatformModel model;
  Vector6d q = model.home();
  for (int k = 0; k < 3; ++k) q(k) += ut(gen);
  for (int k = 3; k < 6; ++k) q(k) += uth(gen);
  return q;
}

TEST(Rotation, OrthonormalWithUnitDeterminantAndEqualsZYXProduct) {
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int n = 0; n < 100; ++n) {
    const Vector3d th(u(gen), u(gen), u(gen));
    const Matrix3d R = CalcRotation<double>(th);
    EXPECT_TRUE(MatrixNear(R * R.transpose(), Matrix3d::Identity(), kRoundoff));
    EXPECT_NEAR(R.determinant(), 1.0, kRoundoff);
    const Matrix3d expected =
        (Eigen::AngleAxisd(th(2), Vector3d::UnitZ()) * Eigen::AngleAxisd(th(1), Vector3d::UnitY()) *
         Eigen::AngleAxisd(th(0), Vector3d::UnitX()))
            .toRotationMatrix();
    EXPECT_TRUE(MatrixNear(R, expected, kRoundoff));
  }
}

TEST(AngularVelocityMap, MatchesFiniteDifferenceOfRotation) {
  std::mt19937 gen(2);
  std::uniform_real_distribution<double> u(-1.2, 1.2), ur(-2.0, 2.0);
  // Central difference with h = 1e-5: truncation ~h²·|R'''| ≈ 1e-10, rounding
  // ~eps/h ≈ 1e-11; 1e-8 leaves a margin for angle rates up to 2 rad/s.
  constexpr double h = 1e-5, kTol = 1e-8;
  for (int n = 0; n < 100; ++n) {
    const Vector3d th(u(gen), u(gen), u(gen));
    const Vector3d th_dot(ur(gen), ur(gen), ur(gen));
    const Matrix3d R = CalcRotation<double>(th);
    const Matrix3d R_dot =
        (CalcRotation<double>(th + h * th_dot) - CalcRotation<double>(th - h * th_dot)) / (2 * h);
    const Matrix3d W = R_dot * R.transpose();
    const Vector3d w_fd(W(2, 1), W(0, 2), W(1, 0));
    EXPECT_TRUE(MatrixNear(W + W.transpose(), Matrix3d::Zero(), kTol));  // skew
    const Vector3d w = CalcAngularVelocityMap<double>(th) * th_dot;
    EXPECT_TRUE(MatrixNear(w, w_fd, kTol));
    // The closed-form inverse inverts E.
    EXPECT_TRUE(MatrixNear(CalcAngleRates<double>(th, w), th_dot, 1e-12));
  }
}

TEST(LegLengthsAndJacobian, AreTheSeparateFunctionsBitForBit) {
  // One evaluation of the legs for l(q) and ∂l/∂q (the filters' measurement
  // model), the same bits as CalcLegLengths and as Bᵀ diag(I, E) from
  // CalcInputMatrix, at random poses.
  const PlatformModel model;
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> d(-1, 1);
  for (int k = 0; k < 100; ++k) {
    Vector6d q = model.home();
    for (int i = 0; i < 3; ++i) q(i) += 0.1 * d(rng);
    for (int i = 3; i < 6; ++i) q(i) += 0.3 * d(rng);
    Matrix6d J;
    const Vector6d l = CalcLegLengthsAndJacobian(model, q, &J);
    EXPECT_TRUE(l == CalcLegLengths(model, q)) << k;
    // ∂l/∂q = Bᵀ diag(I, E(θ)), written out here from B(q) and E(θ).
    const Matrix6d Bt = CalcInputMatrix(model, q).transpose();
    Matrix6d expected = Bt;
    expected.rightCols<3>() = Bt.rightCols<3>() * CalcAngularVelocityMap<double>(q.tail<3>());
    EXPECT_TRUE(J == expected) << k;
    EXPECT_TRUE(CalcLegLengthJacobian(model, q) == expected) << k;
  }
}

TEST(InputMatrix, TransposeMapsTwistToLegLengthRate) {
  const PlatformModel model;
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr double h = 1e-6, kTol = 1e-8;  // central difference: O(h²) + eps/h
  for (int n = 0; n < 100; ++n) {
    const Vector6d q = RandomPose(gen);
    const Vector3d v(u(gen), u(gen), u(gen)), w(u(gen), u(gen), u(gen));
    const Matrix3d R = CalcRotation<double>(q.tail<3>());
    // Move the pose along the twist independently of E(θ): t + v h, exp([w] h) R.
    auto lengths_at = [&](double s) {
      const Matrix3d Rs = Eigen::AngleAxisd(w.norm() * s, w.normalized()).toRotationMatrix() * R;
      Vector6d l;
      for (int i = 0; i < kLegs; ++i) {
        l(i) = (q.head<3>() + v * s + Rs * model.p_PP(i) - model.p_WB(i)).norm();
      }
      return l;
    };
    const Vector6d l_dot_fd = (lengths_at(h) - lengths_at(-h)) / (2 * h);
    Vector6d twist;
    twist << v, w;
    EXPECT_TRUE(MatrixNear(CalcInputMatrix(model, q).transpose() * twist, l_dot_fd, kTol));
    // And the pose Jacobian J_l_q against differences in q directly.
    const Matrix6d J_l_q_fd = CentralDifferenceJacobian(
        [&](const Vector6d& qk) { return CalcLegLengths(model, qk); }, q, h);
    EXPECT_TRUE(MatrixNear(CalcLegLengthJacobian(model, q), J_l_q_fd, kTol));
  }
}

// The double fast path (CalcLegRows, CalcLegWrench, CalcLegLengths,
// CalcInputMatrix: each axis of the six legs a vector) against the template
// CalcLegGeometry, the reference, at random poses with large angles: lengths
// of about 1 m and unit vectors, so rounding is a few ulps of 1; the wrench
// a few ulps of Σ|u_i| (|s_i| = 1, |R p_i × s_i| ≤ ρ < 1).
TEST(LegRows, MatchLegGeometryAtRandomPosesAndLargeAngles) {
  const PlatformModel model;
  std::mt19937 gen(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int n = 0; n < 1000; ++n) {
    Vector6d q = RandomPose(gen, 0.3, 0.0);
    q.tail<3>() << M_PI * unit(gen), 1.45 * unit(gen), M_PI * unit(gen);
    const Vector6d u = 30 * Vector6d::NullaryExpr([&] { return unit(gen); });
    const LegGeometry<double> g = CalcLegGeometry<double>(model, q);
    const LegRows legs = CalcLegRows(model, g.R_WP, q.head<3>());
    for (int i = 0; i < kLegs; ++i) {
      EXPECT_TRUE(MatrixNear(legs.p_PoPi_W.row(i).transpose(), g.p_PoPi_W[i], kRoundoff));
      EXPECT_TRUE(MatrixNear(legs.p_BiPi_W.row(i).transpose(), g.p_BiPi_W[i], kRoundoff));
    }
    EXPECT_TRUE(MatrixNear(legs.length, g.length, kRoundoff));
    EXPECT_TRUE(MatrixNear(CalcLegLengths(model, q), g.length, kRoundoff));
    EXPECT_TRUE(MatrixNear(CalcInputMatrix(model, q), g.B, kRoundoff));
    EXPECT_TRUE(MatrixNear(CalcLegWrench(legs, u), g.B * u, kRoundoff * u.cwiseAbs().sum()));
  }
}

TEST(ForwardKinematics, InvertsInverseKinematicsOnRandomPoses) {
  const PlatformModel model;
  std::mt19937 gen(4);
  constexpr double kTol = 1e-10;  // the required bound; Newton reaches ~1e-15 in lengths
  for (int n = 0; n < 200; ++n) {
    const Vector6d q = RandomPose(gen);
    const ForwardKinematicsResult fk =
        SolveForwardKinematics(model, CalcLegLengths(model, q), model.home());
    ASSERT_TRUE(fk.status.ok()) << fk.status.message;
    EXPECT_LT(fk.iterations, 20);
    EXPECT_LE(fk.residual, 1e-13);
    EXPECT_TRUE(MatrixNear(fk.q, q, kTol));
  }
}

TEST(ForwardKinematics, ReportsNonConvergenceForUnreachableLengths) {
  const PlatformModel model;
  Vector6d lengths = CalcLegLengths(model, model.home());
  lengths(0) = 0.05;  // leg 1 far shorter than its neighbours allow
  lengths(3) = 3.0;
  const ForwardKinematicsResult fk = SolveForwardKinematics(model, lengths, model.home());
  EXPECT_EQ(fk.status.reason, StopReason::kPose);
  EXPECT_GT(fk.residual, 1e-3);
  EXPECT_FALSE(fk.status.message.empty());
}

TEST(PlatformModel, DefaultsAreASymmetricPlatformLevelAtHome) {
  // The reference platform's properties, not its numbers: joints on two
  // circles in their planes, the geometry unchanged by a third of a turn
  // about z (joint i to joint i + 2) and by the mirror y → −y (legs 1 ↔ 2,
  // 3 ↔ 6, 4 ↔ 5), a level home above the base's centre, and so six legs
  // of one length carrying equal hover forces; a platform symmetric about
  // z (I_xx = I_yy) that is a flat plate (I_zz = I_xx + I_yy).
  const PlatformModel model;
  const Vector6d home = model.home();
  EXPECT_EQ(home(0), 0.0);
  EXPECT_EQ(home(1), 0.0);
  EXPECT_GT(home(2), 0.0);
  EXPECT_TRUE(MatrixNear(home.tail<3>(), Vector3d::Zero(), 0.0));
  const Matrix3d third_turn = Eigen::AngleAxisd(2 * M_PI / 3, Vector3d::UnitZ()).toRotationMatrix();
  const Matrix3d mirror = Vector3d(1, -1, 1).asDiagonal();
  constexpr int kMirrored[kLegs] = {1, 0, 5, 4, 3, 2};
  for (int i = 0; i < kLegs; ++i) {
    SCOPED_TRACE("joint " + std::to_string(i));
    EXPECT_EQ(model.p_WB(i).z(), 0.0);
    EXPECT_EQ(model.p_PP(i).z(), 0.0);
    EXPECT_NEAR(model.p_WB(i).norm(), model.p_WB(0).norm(), kRoundoff);
    EXPECT_NEAR(model.p_PP(i).norm(), model.p_PP(0).norm(), kRoundoff);
    EXPECT_GT(model.p_WB(i).norm(), model.p_PP(i).norm());  // the base is the wider
    const int next = (i + 2) % kLegs;
    EXPECT_TRUE(MatrixNear(third_turn * model.p_WB(i), model.p_WB(next), kRoundoff));
    EXPECT_TRUE(MatrixNear(third_turn * model.p_PP(i), model.p_PP(next), kRoundoff));
    EXPECT_TRUE(MatrixNear(mirror * model.p_WB(i), model.p_WB(kMirrored[i]), kRoundoff));
    EXPECT_TRUE(MatrixNear(mirror * model.p_PP(i), model.p_PP(kMirrored[i]), kRoundoff));
  }
  const Vector6d lengths = CalcLegLengths(model, home);
  EXPECT_TRUE(MatrixNear(lengths, Vector6d::Constant(lengths(0)), kRoundoff));
  const Vector6d hover = CalcHoverForces(model, home);
  EXPECT_GT(hover(0), 0.0);  // pushing the platform up against gravity
  EXPECT_TRUE(MatrixNear(hover, Vector6d::Constant(hover(0)), 1e-12 * hover.norm()));
  const Matrix3d I = model.I_P();
  EXPECT_TRUE(MatrixNear(I, Matrix3d(I.diagonal().asDiagonal()), 0.0));
  EXPECT_EQ(I(0, 0), I(1, 1));
  EXPECT_NEAR(I(2, 2), I(0, 0) + I(1, 1), kRoundoff * I(2, 2));
  EXPECT_GT(model.mass(), 0.0);
}

void ExpectRejected(const PlatformParameters& p, const std::string& field) {
  try {
    PlatformModel model(p);
    ADD_FAILURE() << "accepted invalid " << field;
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field().rfind(field, 0), 0u) << e.what();
  }
}

TEST(PlatformModel, ValidationNamesTheField) {
  PlatformParameters p;
  p.mass = 0;
  ExpectRejected(p, "platform.mass");
  p = {};
  p.inertia = {0.28, -0.1, 0.56};
  ExpectRejected(p, "platform.inertia[1]");
  p = {};
  p.inertia = {0.1, 0.1, 0.56};  // violates the triangle inequality
  ExpectRejected(p, "platform.inertia");
  p = {};
  p.base_angles_deg = {0, 0, 110, 130, 230, 250};
  ExpectRejected(p, "platform.base_angles_deg");
  p = {};
  p.home = {0, 0, 0, 0, 0, 0};  // platform in the base plane: B singular
  ExpectRejected(p, "platform.home");
  p = {};
  p.inertia = {0.28, 0.28, 0.56};  // the thin plate: equality holds and is accepted
  EXPECT_NO_THROW(PlatformModel{p});
}

}  // namespace
}  // namespace stewart
