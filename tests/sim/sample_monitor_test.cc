// The stop conditions of the closed loop (sim/sample_monitor.h), each on a
// hand-built sample that trips it, against thresholds and leg lengths
// computed here.
#include "stewart/sim/sample_monitor.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "stewart/model/kinematics.h"

namespace stewart {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The platform at rest at `q`, its estimate exact, finite leg forces.
Sample AtPose(const Vector6d& q, double t = 0.25) {
  Sample s;
  s.t = t;
  s.chi = Vector12d::Zero();
  s.chi.head<6>() = q;
  s.x_hat = Vector18d::Zero();
  s.x_hat.head<12>() = s.chi;
  s.u = Vector6d::Constant(5.0);
  return s;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(SampleMonitor, HomeAtRestTripsNothing) {
  const PlatformModel model;
  const ScenarioConfig config;
  SampleMonitor monitor(model, config);
  const Sample s = AtPose(model.home());
  EXPECT_TRUE(monitor.CheckInterruption(s.t).ok());
  EXPECT_TRUE(monitor.CheckTruth(s).ok());
  EXPECT_TRUE(monitor.CheckEstimate(s).ok());
  EXPECT_TRUE(SampleMonitor::CheckControl(s).ok());
}

TEST(SampleMonitor, LegsShorterThanTheMinimumAreADegeneratePose) {
  const PlatformModel model;
  ScenarioConfig config;
  const Vector6d l = CalcLegLengths(model, model.home());
  config.monitor.min_leg_length = l.minCoeff();  // "not longer than": trips at equality
  const Status s = SampleMonitor(model, config).CheckTruth(AtPose(model.home()));
  EXPECT_EQ(s.reason, StopReason::kPose);
  EXPECT_EQ(s.time, 0.25);
  EXPECT_TRUE(Contains(s.message, "degenerate pose")) << s.message;
}

TEST(SampleMonitor, LegsOutsideTheStrokeStopTheRunNamingTheLeg) {
  const PlatformModel model;
  // Raised 2 cm and tilted: the legs differ, the longest and shortest known here.
  Vector6d q = model.home();
  q(2) += 0.02;
  q(3) = 0.05;
  const Vector6d l = CalcLegLengths(model, q);
  Eigen::Index shortest = 0, longest = 0;
  l.minCoeff(&shortest);
  l.maxCoeff(&longest);
  ASSERT_NE(shortest, longest);
  ScenarioConfig config;
  config.actuator.stroke_max = l(longest) - 1e-6;
  Status s = SampleMonitor(model, config).CheckTruth(AtPose(q));
  EXPECT_EQ(s.reason, StopReason::kStroke);
  EXPECT_TRUE(Contains(s.message, "leg " + std::to_string(longest + 1) + " ")) << s.message;
  EXPECT_TRUE(Contains(s.message, "above the stroke range")) << s.message;
  config.actuator.stroke_max = std::numeric_limits<double>::infinity();
  config.actuator.stroke_min = l(shortest) + 1e-6;
  s = SampleMonitor(model, config).CheckTruth(AtPose(q));
  EXPECT_EQ(s.reason, StopReason::kStroke);
  EXPECT_TRUE(Contains(s.message, "leg " + std::to_string(shortest + 1) + " ")) << s.message;
  EXPECT_TRUE(Contains(s.message, "below the stroke range")) << s.message;
}

TEST(SampleMonitor, TruthChecksThePoseBeforeItsValidity) {
  // θy 0.1 rad from π/2 (within the default 0.2 rad margin): angle-chart,
  // unless a leg is out of its stroke first.
  const PlatformModel model;
  Vector6d q = model.home();
  q(4) = kPi / 2 - 0.1;
  ScenarioConfig config;
  EXPECT_EQ(SampleMonitor(model, config).CheckTruth(AtPose(q)).reason, StopReason::kAngleChart);
  config.actuator.stroke_max = CalcLegLengths(model, q).maxCoeff() / 2;
  EXPECT_EQ(SampleMonitor(model, config).CheckTruth(AtPose(q)).reason, StopReason::kStroke);
}

TEST(SampleMonitor, EstimateNearTheChartSingularityStopsTheRun) {
  const PlatformModel model;
  const ScenarioConfig config;
  Sample s = AtPose(model.home());
  s.x_hat(state::kAngle + 1) = -kPi / 2 + 0.05;
  SampleMonitor monitor(model, config);
  const Status status = monitor.CheckEstimate(s);
  EXPECT_EQ(status.reason, StopReason::kAngleChart);
  EXPECT_EQ(status.message.rfind("estimated θy", 0), 0u) << status.message;
}

TEST(SampleMonitor, NisAboveItsLimitForTheWholeWindowStopsTheRun) {
  const PlatformModel model;
  ScenarioConfig config;
  config.sample_period = 1e-3;
  config.monitor.nis_limit = 10;
  config.monitor.nis_window = 0.005;
  const long window = 5;  // 0.005 s / 1 ms
  SampleMonitor monitor(model, config);
  Sample s = AtPose(model.home());
  s.nis = 11;
  for (long k = 1; k < window; ++k) ASSERT_TRUE(monitor.CheckEstimate(s).ok()) << k;
  s.nis = 10;  // at the limit, not above: the run starts again
  ASSERT_TRUE(monitor.CheckEstimate(s).ok());
  EXPECT_EQ(monitor.nis_run(), 0);
  s.nis = 11;
  for (long k = 1; k < window; ++k) ASSERT_TRUE(monitor.CheckEstimate(s).ok()) << k;
  const Status status = monitor.CheckEstimate(s);
  EXPECT_EQ(status.reason, StopReason::kFilter);
  EXPECT_EQ(status.message,
            "the filter is inconsistent (monitor.nis_limit): NIS above 10 for 0.005 s (now 11)");
}

TEST(SampleMonitor, TheNisMonitorIsOffByDefault) {
  const PlatformModel model;
  const ScenarioConfig config;
  EXPECT_EQ(config.monitor.nis_limit, std::numeric_limits<double>::infinity());
  SampleMonitor monitor(model, config);
  Sample s = AtPose(model.home());
  s.nis = 1e300;
  for (int k = 0; k < 5000; ++k) ASSERT_TRUE(monitor.CheckEstimate(s).ok()) << k;
}

// A window of 5 samples of either divergence quantity beyond its bound
// stops the run; one sample back inside starts the count again.
TEST(SampleMonitor, AnEstimateBeyondTheSensorsOrThePhysicsForTheWindowHasDiverged) {
  const PlatformModel model;
  ScenarioConfig config;
  config.monitor.divergence_window = 0.005;
  const double force_bound = 100;
  SampleMonitor monitor(model, config, nullptr, force_bound);
  Sample s = AtPose(model.home());
  s.leg_innovation = 0.021;  // above the default 0.02 m
  for (int k = 1; k < 5; ++k) ASSERT_TRUE(monitor.CheckEstimate(s).ok()) << k;
  s.leg_innovation = 0.02;  // at the bound, not above
  ASSERT_TRUE(monitor.CheckEstimate(s).ok());
  EXPECT_EQ(monitor.divergence_run(), 0);
  s.leg_innovation = 0.03;
  for (int k = 1; k < 5; ++k) ASSERT_TRUE(monitor.CheckEstimate(s).ok()) << k;
  Status status = monitor.CheckEstimate(s);
  EXPECT_EQ(status.reason, StopReason::kFilter);
  EXPECT_EQ(status.message,
            "the filter diverged: its prediction missed a measured leg by 0.03 m (bound 0.02 m) "
            "for 0.005 s");

  SampleMonitor forces(model, config, nullptr, force_bound);
  s.leg_innovation = 0;
  s.x_hat.segment<3>(state::kForce) = Vector3d(0, 60, 80);  // |f̂| = 100: at the bound
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(forces.CheckEstimate(s).ok()) << k;
  s.x_hat(state::kForce + 2) = 81;
  for (int k = 1; k < 5; ++k) ASSERT_TRUE(forces.CheckEstimate(s).ok()) << k;
  status = forces.CheckEstimate(s);
  EXPECT_EQ(status.reason, StopReason::kFilter);
  EXPECT_TRUE(Contains(status.message, "|f̂| = 100.8 N (bound 100 N)")) << status.message;
}

TEST(SampleMonitor, TheDefaultForceBoundIsTenTimesTheWeightAndTheLargestForce) {
  ScenarioConfig config;  // the paper's step, f = (1, -0.5, 7) N
  const ExternalLoad load = config.force.MakeLoad(config.sample_period);
  const double expected = 10 * (1.5 * 9.81 + std::sqrt(1 + 0.25 + 49));
  EXPECT_NEAR(DivergenceForceBound(config, load, 8001), expected, 1e-12 * expected);
  config.design = config.platform;
  config.design->mass = 3.0;  // the design's weight, not the plant's
  EXPECT_NEAR(DivergenceForceBound(config, load, 8001), expected + 10 * 1.5 * 9.81, 1e-9);
  config.monitor.divergence_force = 42;
  EXPECT_EQ(DivergenceForceBound(config, load, 8001), 42);
}

TEST(SampleMonitor, NonFiniteForcesAreAControllerFailure) {
  const PlatformModel model;
  Sample s = AtPose(model.home());
  s.u(4) = std::numeric_limits<double>::infinity();
  const Status status = SampleMonitor::CheckControl(s);
  EXPECT_EQ(status.reason, StopReason::kController);
  EXPECT_EQ(status.time, 0.25);
}

TEST(SampleMonitor, TheCancelFlagInterrupts) {
  const PlatformModel model;
  std::atomic<bool> cancel{false};
  const SampleMonitor monitor(model, ScenarioConfig{}, &cancel);
  EXPECT_TRUE(monitor.CheckInterruption(0.5).ok());
  cancel = true;
  const Status status = monitor.CheckInterruption(0.5);
  EXPECT_EQ(status.reason, StopReason::kInterrupted);
  EXPECT_EQ(status.time, 0.5);
}

TEST(SampleMonitor, AFilterFailureGetsTheSampleTime) {
  const Status failed = SampleMonitor::CheckFilter({StopReason::kFilter, 0, "x"}, 0.125);
  EXPECT_EQ(failed.reason, StopReason::kFilter);
  EXPECT_EQ(failed.time, 0.125);
  EXPECT_EQ(failed.message, "x");
  EXPECT_TRUE(SampleMonitor::CheckFilter({}, 0.125).ok());
}

}  // namespace
}  // namespace stewart
