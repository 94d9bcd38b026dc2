// The physical-validity monitors (sim/validity_monitor.h) against
// independent computations: the chart distance from its definition, the
// conditioning from an SVD, the joint heights from the rotation's last row
// in closed form, and cond E(θ) = (1 + |sin θy|)/cos θy behind the default
// margin (doc/model.md "Physical validity").
#include "stewart/sim/validity_monitor.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/SVD>

#include "stewart/model/kinematics.h"
#include "stewart/sim/scenario.h"

namespace stewart {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vector6d Pose(double z, double tx, double ty, double tz) {
  Vector6d q;
  q << 0, 0, z, tx, ty, tz;
  return q;
}

TEST(ValidityMonitor, ChartDistanceIsTheDistanceToTheNearestOddHalfTurn) {
  // min over k of |θy − (π/2 + kπ)|, by brute force over k.
  for (const double theta :
       {0.0, 0.3, -0.3, 1.5, -1.5, kPi / 2, -kPi / 2, 1.7, kPi, 4.6, -4.6, 14.2, -14.2}) {
    double expected = std::numeric_limits<double>::infinity();
    for (int k = -10; k <= 10; ++k)
      expected = std::min(expected, std::fabs(theta - (kPi / 2 + k * kPi)));
    EXPECT_NEAR(AngleChartDistance(theta), expected, 1e-12) << theta;  // rounding of π only
  }
}

TEST(ValidityMonitor, ConditionOfEMatchesTheClosedFormBehindTheDefaultMargin) {
  // σ(E) = √(1 ± sin θy), 1: cond E = (1 + |sin θy|)/cos θy, ≈ 2/cos θy near ±π/2.
  for (const double theta_y : {0.0, 0.5, 1.0, 1.3, 1.45, 1.55, -1.2}) {
    const Vector3d theta(0.4, theta_y, -0.7);
    const Eigen::JacobiSVD<Matrix3d> svd(CalcAngularVelocityMap<double>(theta));
    const double cond = svd.singularValues()(0) / svd.singularValues()(2);
    EXPECT_NEAR(cond, (1 + std::fabs(std::sin(theta_y))) / std::cos(theta_y), 1e-9 * cond);
  }
  // The default margin: cond E ≈ 10 at its edge (|θy| = π/2 − 0.2).
  const double edge = kPi / 2 - FailureMonitor{}.angle_chart_margin;
  EXPECT_NEAR((1 + std::sin(edge)) / std::cos(edge), 9.967, 0.001);  // = (1 + cos 0.2)/sin 0.2
}

TEST(ValidityMonitor, LowestHeightIsThatOfTheLowestJointOrTheOrigin) {
  const PlatformModel model;  // reference platform: joints at radius 0.4 m, angles below
  EXPECT_DOUBLE_EQ(LowestPlatformHeight(model, Pose(1.0, 0, 0, 0)), 1.0);  // level: all at z
  // Tilted by θx about x: joint i rises by sin θx · y_i (R's last row is
  // (0, sin θx, cos θx) at θy = 0); the lowest joint is the one with the
  // least y, joint 6 at 290°.
  const double tx = 0.3;
  int which = -1;
  const double lowest = LowestPlatformHeight(model, Pose(1.0, tx, 0, 0), &which);
  EXPECT_NEAR(lowest, 1.0 + std::sin(tx) * 0.4 * std::sin(290 * kPi / 180), 1e-12);
  EXPECT_EQ(which, 6);
  // With every joint on one side of the origin (y > 0), tilting by θx = π/2
  // lifts them all (z = 1 + y_i): the origin itself is the lowest point.
  PlatformParameters one_sided;
  one_sided.platform_angles_deg = {10, 20, 30, 40, 50, 60};
  const PlatformModel side(one_sided);
  EXPECT_NEAR(LowestPlatformHeight(side, Pose(1.0, kPi / 2, 0, 0), &which), 1.0, 1e-12);
  EXPECT_EQ(which, 0);
}

TEST(ValidityMonitor, ConditioningIsTheRatioOfBsExtremeSingularValues) {
  const PlatformModel model;
  for (const Vector6d& q : {Pose(1.0, 0, 0, 0), Pose(1.2, 0.3, -0.2, 0.1), Pose(1.0, 0, 0, 1.5),
                            Pose(1.0, 0, 0, 1.55), Pose(3.0, 0, 0, 0)}) {
    const Eigen::JacobiSVD<Matrix6d> svd(CalcInputMatrix(model, q));
    const double expected = svd.singularValues()(5) / svd.singularValues()(0);
    // Through the eigenvalues of BᵀB: relative error ~ ε/ratio², far below 1e-9 here.
    EXPECT_NEAR(InputMatrixConditioning(model, q), expected, 1e-9) << q.transpose();
  }
  // The reference platform's twist singularity (θz ≈ ±90°) lies below the
  // default threshold, its home far above it.
  EXPECT_LT(InputMatrixConditioning(model, Pose(1.0, 0, 0, 1.55)),
            FailureMonitor{}.min_conditioning);
  EXPECT_GT(InputMatrixConditioning(model, Pose(1.0, 0, 0, 0)),
            10 * FailureMonitor{}.min_conditioning);
}

TEST(ValidityMonitor, EachCheckNamesItsQuantity) {
  const PlatformModel model;
  const FailureMonitor on;
  EXPECT_TRUE(CheckTrueValidity(model, on, Pose(1.0, 0.1, -0.2, 0.3), 0.5).ok());

  Status s = CheckTrueValidity(model, on, Pose(1.0, 0, kPi / 2 - 0.1, 0), 0.5);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.reason, StopReason::kAngleChart);
  EXPECT_EQ(s.time, 0.5);
  EXPECT_NE(s.message.find("true θy"), std::string::npos) << s.message;

  s = CheckTrueValidity(model, on, Pose(0.05, 0.3, 0, 0), 0.5);  // joint 6 at 0.05 − 0.111 m
  EXPECT_EQ(s.reason, StopReason::kBelowBase);
  EXPECT_NE(s.message.find("platform joint 6"), std::string::npos) << s.message;

  s = CheckTrueValidity(model, on, Pose(1.0, 0, 0, 1.55), 0.5);
  EXPECT_EQ(s.reason, StopReason::kSingular);

  Vector18d x_hat = Vector18d::Zero();
  x_hat(state::kAngle + 1) = -kPi / 2 + 0.05;
  s = CheckEstimateValidity(on, x_hat, 0.25);
  EXPECT_EQ(s.reason, StopReason::kAngleChart);
  EXPECT_NE(s.message.find("estimated θy"), std::string::npos) << s.message;

  // The documented off values pass every one of these poses.
  FailureMonitor off;
  off.angle_chart_margin = 0;
  off.min_joint_height = -std::numeric_limits<double>::infinity();
  off.min_conditioning = 0;
  for (const Vector6d& q :
       {Pose(1.0, 0, kPi / 2 - 1e-9, 0), Pose(-5.0, 0.3, 0, 0), Pose(1.0, 0, 0, kPi / 2)}) {
    EXPECT_TRUE(CheckTrueValidity(model, off, q, 0).ok()) << q.transpose();
  }
  EXPECT_TRUE(CheckEstimateValidity(off, x_hat, 0).ok());
}

TEST(ValidityMonitor, ThresholdsAreValidated) {
  const auto rejected = [](void (*edit)(FailureMonitor&), const std::string& field) {
    ScenarioConfig c;
    edit(c.monitor);
    try {
      c.Validate();
      return std::string("accepted");
    } catch (const InvalidParameter& e) {
      return e.field() == field ? std::string("ok") : "wrong field " + e.field();
    }
  };
  EXPECT_EQ(rejected([](FailureMonitor& m) { m.angle_chart_margin = -0.1; },
                     "monitor.angle_chart_margin"),
            "ok");
  EXPECT_EQ(
      rejected([](FailureMonitor& m) { m.angle_chart_margin = 1.6; }, "monitor.angle_chart_margin"),
      "ok");
  EXPECT_EQ(rejected(
                [](FailureMonitor& m) {
                  m.angle_chart_margin = std::numeric_limits<double>::quiet_NaN();
                },
                "monitor.angle_chart_margin"),
            "ok");
  EXPECT_EQ(
      rejected(
          [](FailureMonitor& m) { m.min_joint_height = std::numeric_limits<double>::infinity(); },
          "monitor.min_joint_height"),
      "ok");
  EXPECT_EQ(
      rejected(
          [](FailureMonitor& m) { m.min_joint_height = std::numeric_limits<double>::quiet_NaN(); },
          "monitor.min_joint_height"),
      "ok");
  EXPECT_EQ(
      rejected([](FailureMonitor& m) { m.min_conditioning = 1.0; }, "monitor.min_conditioning"),
      "ok");
  EXPECT_EQ(
      rejected([](FailureMonitor& m) { m.min_conditioning = -0.01; }, "monitor.min_conditioning"),
      "ok");
}

}  // namespace
}  // namespace stewart
