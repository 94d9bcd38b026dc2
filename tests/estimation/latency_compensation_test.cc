// The believed delay and actuator lag around a filter
// (estimation/latency_compensation.h): the lag's mean force against its
// integral, the delayed filter against an undelayed one fed the same
// measurements, and the re-prediction against the model's own steps.
#include "stewart/estimation/latency_compensation.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "stewart/model/kinematics.h"
#include "stewart/model/linearization.h"

namespace stewart {
namespace {

constexpr double kDt = 1e-3;

TEST(BelievedActuator, MeanForceIsTheIntegralOfTheLagOverTheSample) {
  const double tau = 0.005;
  Vector6d u0, command;
  u0 << 1, 2, 3, 4, 5, 6;
  command << -2, 0, 7, 4, 1, 10;
  BelievedActuator actuator(tau, u0);
  const Vector6d mean = actuator.Hold(command, kDt);
  // Midpoint rule over 10⁴ slices of the exact u(t): error ≈ Δt²/24·|ü| ≪ 1e-9.
  Vector6d integral = Vector6d::Zero();
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * kDt / n;
    integral += command + (u0 - command) * std::exp(-t / tau);
  }
  integral /= n;
  EXPECT_LT((mean - integral).cwiseAbs().maxCoeff(), 1e-9);
  const Vector6d end = command + (u0 - command) * std::exp(-kDt / tau);
  EXPECT_LT((actuator.output() - end).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(BelievedActuator, AnIdealActuatorPassesTheCommand) {
  BelievedActuator actuator(0.0, Vector6d::Zero());
  const Vector6d command = Vector6d::Constant(3.5);
  EXPECT_EQ(actuator.Hold(command, kDt), command);
}

// Leg lengths of a platform swaying about home, with noise: measurements a
// filter can fuse, sample by sample.
std::vector<Vector9d> Measurements(const PlatformModel& model, int n) {
  std::mt19937 gen(7);
  std::normal_distribution<double> noise(0, 1e-5);
  std::vector<Vector9d> y(n);
  for (int k = 0; k < n; ++k) {
    Vector6d q = model.home();
    q(2) += 0.002 * std::sin(0.02 * k);
    q(4) += 0.003 * std::sin(0.013 * k);
    y[k].head<6>() = CalcLegLengths(model, q);
    for (int i = 0; i < 6; ++i) y[k](i) += noise(gen);
    y[k].tail<3>() = Vector3d(0.1, 0, 0);
  }
  return y;
}

// With a believed delay d the wrapped filter is, at sample k, an undelayed
// filter at sample k − d, bit for bit: the same predictions with the same
// inputs, the same measurements. Its first d samples fuse nothing.
TEST(LatencyCompensation, TheFilterRunsTheDelayBehindOnTheSameNumbers) {
  const PlatformModel model;
  const EstimatorOptions options;
  const SensorOptions sensors;
  const int d = 4, n = 40;
  const std::vector<Vector9d> y = Measurements(model, n);
  const Vector6d u0 = CalcOperatingPoint(model).u0;
  auto reference = MakeEstimator(model, options, sensors, y[0], kDt);
  LatencyCompensation delayed(MakeEstimator(model, options, sensors, y[0], kDt), model, options, d,
                              0.0, u0);
  std::vector<Vector18d> reference_estimates;
  std::vector<Vector6d> inputs;
  for (int k = 0; k < n; ++k) {
    Vector6d u = u0;
    u(k % 6) += 0.01 * k;  // inputs that differ from sample to sample
    if (k > 0) {
      ASSERT_TRUE(reference->Predict(inputs.back(), kDt).ok());
      ASSERT_TRUE(delayed.Predict(inputs.back(), kDt).ok());
    }
    ASSERT_TRUE(reference->Update(y[k]).status.ok());
    reference_estimates.push_back(reference->estimate());
    const EstimatorUpdate update = delayed.Update(y[std::max(0, k - d)]);
    ASSERT_TRUE(update.status.ok()) << k;
    EXPECT_EQ(std::isnan(update.nis), k > 0 && k <= d) << k;
    const int fused = std::max(0, k - d);
    EXPECT_EQ(delayed.inner().estimate(), reference_estimates[fused]) << k;
    inputs.push_back(u);
  }
}

// The re-predicted estimate is the fused one carried through the inputs
// held since, step by step with the filter's own model (RK4).
TEST(LatencyCompensation, TheEstimateIsTheFusedOneRepredictedThroughTheHeldInputs) {
  const PlatformModel model;
  const EstimatorOptions options;
  const SensorOptions sensors;
  const int d = 3;
  const std::vector<Vector9d> y = Measurements(model, 20);
  const Vector6d u0 = CalcOperatingPoint(model).u0;
  LatencyCompensation delayed(MakeEstimator(model, options, sensors, y[0], kDt), model, options, d,
                              0.0, u0);
  const PlatformFilterModel filter_model(model);
  std::vector<Vector6d> inputs;
  for (int k = 0; k < 20; ++k) {
    Vector6d u = u0 + Vector6d::Constant(0.05 * k);
    if (k > 0) {
      ASSERT_TRUE(delayed.Predict(inputs.back(), kDt).ok());
    }
    ASSERT_TRUE(delayed.Update(y[std::max(0, k - d)]).status.ok());
    Vector18d x = delayed.inner().estimate();
    for (int i = std::max(0, k - d); i < k; ++i)
      x = filter_model.Predict(x, inputs[i], kDt, nullptr);
    EXPECT_EQ(delayed.estimate(), x) << k;
    // The covariance grew from the fused one by the motion over the span.
    if (k > 0) {
      EXPECT_GT(delayed.covariance()(state::kPosition, state::kPosition),
                delayed.inner().covariance()(state::kPosition, state::kPosition))
          << k;
    }
    inputs.push_back(u);
  }
}

// mh-ekf's no-force hypothesis holds f ≡ 0 exactly (zero variance): the
// re-prediction adds no process noise there, so the force stays known.
TEST(LatencyCompensation, StatesHeldExactlyGetNoProcessNoise) {
  const PlatformModel model;
  EstimatorOptions options;
  options.kind = EstimatorOptions::Kind::kMhEkf;
  const SensorOptions sensors;
  // The platform at rest at home under its hover forces, measured with noise.
  std::mt19937 gen(11);
  std::normal_distribution<double> noise(0, 1e-5);
  std::vector<Vector9d> y(12);
  for (Vector9d& yk : y) {
    yk.head<6>() = CalcLegLengths(model, model.home());
    for (int i = 0; i < 6; ++i) yk(i) += noise(gen);
    yk.tail<3>() = Vector3d(0.1, 0, 0);
  }
  const Vector6d u0 = CalcOperatingPoint(model).u0;
  LatencyCompensation delayed(MakeEstimator(model, options, sensors, y[0], kDt), model, options, 3,
                              0.0, u0);
  for (int k = 0; k < 12; ++k) {
    if (k > 0) {
      ASSERT_TRUE(delayed.Predict(u0, kDt).ok());
    }
    ASSERT_TRUE(delayed.Update(y[std::max(0, k - 3)]).status.ok());
    ASSERT_LT(delayed.diagnostics().mode_probability(1), 0.5);  // no force
    EXPECT_TRUE((delayed.covariance().block<3, 3>(state::kForce, state::kForce).array() == 0).all())
        << k;
    EXPECT_TRUE((delayed.estimate().segment<3>(state::kForce).array() == 0).all()) << k;
  }
}

TEST(LatencyCompensation, NeitherDelayNorLagIsThePlainFilter) {
  const PlatformModel model;
  const EstimatorOptions options;
  const SensorOptions sensors;
  const Vector9d y0 = Measurements(model, 1)[0];
  const auto plain =
      MakeBelievingEstimator(model, options, sensors, 0.0, CalcOperatingPoint(model).u0, y0, kDt);
  EXPECT_EQ(dynamic_cast<const LatencyCompensation*>(plain.get()), nullptr);
  SensorOptions delayed = sensors;
  delayed.delay = 2;
  const auto wrapped =
      MakeBelievingEstimator(model, options, delayed, 0.0, CalcOperatingPoint(model).u0, y0, kDt);
  EXPECT_NE(dynamic_cast<const LatencyCompensation*>(wrapped.get()), nullptr);
  EstimatorOptions not_told = options;
  not_told.believed.delay = 0;  // told nothing: the plain filter again
  const auto plain_again =
      MakeBelievingEstimator(model, not_told, delayed, 0.0, CalcOperatingPoint(model).u0, y0, kDt);
  EXPECT_EQ(dynamic_cast<const LatencyCompensation*>(plain_again.get()), nullptr);
}

TEST(BelievedSensors, NullTakesTheTruthAndANumberReplacesIt) {
  SensorOptions truth;
  truth.leg_length_resolution = 1e-4;
  truth.delay = 5;
  truth.point_axes = {true, false, true};
  EstimatorOptions::Beliefs believed;
  SensorOptions s = BelievedSensors(truth, believed);
  EXPECT_EQ(s.leg_length_resolution, 1e-4);
  EXPECT_EQ(s.delay, 5);
  believed.leg_length_resolution = 0;
  believed.delay = 2;
  believed.point_std = 0.01;
  s = BelievedSensors(truth, believed);
  EXPECT_EQ(s.leg_length_resolution, 0);
  EXPECT_EQ(s.delay, 2);
  EXPECT_EQ(s.point_std, 0.01);
  EXPECT_EQ(s.leg_length_std, truth.leg_length_std);
  EXPECT_EQ(s.point_axes, truth.point_axes);
  EXPECT_EQ(BelievedTimeConstant(0.005, believed), 0.005);
  believed.time_constant = 0;
  EXPECT_EQ(BelievedTimeConstant(0.005, believed), 0);
}

TEST(BelievedSensors, TheMeasurementCovarianceAddsTheRoundingVariance) {
  SensorOptions s;
  s.leg_length_std = 1e-5;
  s.leg_length_resolution = 1e-4;
  const Matrix9d R = CalcMeasurementNoiseCovariance(s);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(R(i, i), 1e-10 + 1e-8 / 12);
  EXPECT_DOUBLE_EQ(R(6, 6), s.point_std * s.point_std);  // the point is not quantised
  s.leg_length_resolution = 0;
  EXPECT_EQ(CalcMeasurementNoiseCovariance(s)(0, 0), 1e-5 * 1e-5);  // exactly σ²
}

}  // namespace
}  // namespace stewart
