// The bias force of mh-ekf under a design-model error (doc/model.md "Model
// error and abrupt changes") and the pose-variance floor of coarse encoders
// (estimation/quantisation_floor.h), in closed-loop runs and on matrices.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "stewart/estimation/quantisation_floor.h"
#include "stewart/sim/closed_loop.h"
#include "stewart/sim/metrics.h"

namespace stewart {
namespace {

// The paper's platform under a design 3 % heavier, no push, for `duration`.
ScenarioConfig HeavierDesignWithoutForce(double bias_std, double duration) {
  ScenarioConfig c;
  c.duration = duration;
  c.force.vector = Vector3d::Zero();
  c.design = c.platform;
  c.design->mass = 1.03 * c.platform.mass;
  c.estimator.kind = EstimatorOptions::Kind::kMhEkf;
  c.estimator.bias.process_std = bias_std;
  return c;
}

// The identity of a mass error (doc/model.md "Design model"): the wrench the
// design leaves is (m_design − m_true) g e_z at the centre of mass; the bias
// takes it, the no-force hypothesis holds, and no push is ever claimed.
TEST(ModelError, TheBiasForceTakesTheMassErrorAndNoPushIsClaimed) {
  const ScenarioConfig c = HeavierDesignWithoutForce(1e-5, 4.0);
  ClosedLoop loop(c);
  MetricsAccumulator metrics(PlatformModel(c.platform).home(), c.steady_from);
  while (!loop.done()) {
    ASSERT_TRUE(loop.Step().ok()) << loop.status().message;
    metrics.OnSample(loop.sample());
  }
  const Vector3d expected(0, 0, (c.design->mass - c.platform.mass) * c.platform.gravity);
  const Vector3d bias = loop.estimator().bias_force();
  // 2 % of the 0.44 N: the estimate's noise and the design's other
  // differences (none here) over the last samples.
  EXPECT_NEAR(bias.z(), expected.z(), 0.02 * expected.z()) << bias.transpose();
  EXPECT_LT(bias.head<2>().norm(), 0.02 * expected.z());
  EXPECT_GT(loop.sample().mode_probability(0), 0.99);
  const Metrics m = metrics.Result();
  EXPECT_EQ(m.false_alarms, 0);
  EXPECT_EQ(m.mode_switches, 0);
  EXPECT_LT(m.steady_angle_error, 1e-4);  // no moment applied at the point of the last push
}

// Without the bias the same run flips between the hypotheses: the no-force
// hypothesis cannot explain the persistent wrench.
TEST(ModelError, WithoutTheBiasTheMassErrorRaisesFalseAlarms) {
  const ScenarioConfig c = HeavierDesignWithoutForce(0.0, 4.0);
  MetricsAccumulator metrics(PlatformModel(c.platform).home(), c.steady_from);
  ASSERT_TRUE(RunClosedLoop(c, &metrics).status.ok());
  EXPECT_GT(metrics.Result().false_alarms, 0);
}

TEST(QuantisationFloor, OnlyEncodersCoarserThanTheirDitherGetAFloor) {
  EXPECT_EQ(LegVarianceFloor(1e-5, 0.0), 0.0);
  EXPECT_EQ(LegVarianceFloor(1e-5, 1e-4), 1e-8 / 12);
  EXPECT_EQ(LegVarianceFloor(6e-5, 1e-4), 0.0);  // σ ≥ q/2: the noise dithers
}

TEST(QuantisationFloor, EveryLegVarianceReachesTheFloorAndPStaysPositive) {
  const PlatformModel model;
  Vector6d pose = model.home();
  pose(0) += 0.01;
  pose(4) += 0.02;
  std::mt19937 gen(3);
  std::normal_distribution<double> n(0, 1);
  Mat<double, 12, 12> A;
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 12; ++j) A(i, j) = n(gen);
  }
  Matrix12d P = 1e-12 * A * A.transpose();  // far below the floor
  P(0, 0) = 1e-6;                           // one direction far above it
  const Matrix12d before = P;
  const double floor = 1e-8 / 12;
  ASSERT_TRUE(FloorLegVariance(model, pose, floor, &P));
  Matrix6d J;
  CalcLegLengthsAndJacobian(model, pose, &J);
  const Vector6d legs = (J * P.topLeftCorner<6, 6>() * J.transpose()).diagonal();
  for (int i = 0; i < 6; ++i) EXPECT_GE(legs(i), floor * (1 - 1e-9)) << i;
  EXPECT_TRUE((P.bottomRightCorner<6, 6>() == before.bottomRightCorner<6, 6>()));
  EXPECT_TRUE((P.topRightCorner<6, 6>() == before.topRightCorner<6, 6>()));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix12d>(P).eigenvalues().minCoeff(), 0);
  // Already above the floor: nothing changes.
  const Matrix12d floored = P;
  EXPECT_FALSE(FloorLegVariance(model, pose, 0.5 * floor, &P));
  EXPECT_EQ(P, floored);
}

}  // namespace
}  // namespace stewart
