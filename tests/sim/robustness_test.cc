// Model error, real sensors and actuators (doc/model.md "Design model,
// sensors, actuators, LQR"): each check against a physics identity or an
// independent computation, its tolerance beside it.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "stewart/model/dynamics.h"
#include "stewart/model/kinematics.h"
#include "stewart/sim/actuator_lag.h"
#include "stewart/sim/closed_loop.h"
#include "stewart/sim/cvode_plant.h"
#include "stewart/sim/sensors.h"

#include "sample_recorder.h"

namespace stewart {
namespace {

// No external force, point at the origin (so r̂ × f̂ plays no part).
ScenarioConfig Unloaded(bool feedforward) {
  ScenarioConfig c;
  c.force.vector = Vector3d::Zero();
  c.force.point.position = Vector3d::Zero();
  c.controller.feedforward = feedforward;
  c.duration = 8.0;  // poles (−2, −3): transients ~e^{−2t}, gone by 6 s
  return c;
}

// Mean of `get` (a vector) over the samples from t ≥ from.
template <typename F>
Eigen::VectorXd MeanFrom(const std::vector<Sample>& samples, double from, F get) {
  Eigen::VectorXd sum;
  long n = 0;
  for (const Sample& s : samples) {
    if (s.t < from) continue;
    const Eigen::VectorXd v = get(s);
    sum = n == 0 ? v : Eigen::VectorXd(sum + v);
    ++n;
  }
  return sum / static_cast<double>(n);
}

// The unloaded run with the design mass ratio × the true mass.
std::vector<Sample> RunMassError(double ratio, bool feedforward, ScenarioConfig* config) {
  ScenarioConfig& c = *config;
  c = Unloaded(feedforward);
  c.design = c.platform;
  c.design->mass = ratio * c.platform.mass;
  return RunAndRecord(c);
}

TEST(DesignModel, SteadyForceEstimateIsTheMassErrorTimesGravity) {
  for (double ratio : {0.95, 1.05}) {
    ScenarioConfig c;
    const std::vector<Sample> s = RunMassError(ratio, true, &c);
    const Vector3d f_hat = MeanFrom(
        s, 6.0, [](const Sample& x) { return Eigen::VectorXd(x.x_hat.segment<3>(state::kForce)); });
    // The filter's model needs m_design g from the legs to hover, the legs
    // give m_true g: the difference is an upward load (m_d − m_t) g e_z.
    const double expected = (c.design->mass - c.platform.mass) * c.platform.gravity;
    EXPECT_NEAR(f_hat.z(), expected, 0.02 * std::abs(expected)) << "ratio " << ratio;
    EXPECT_LE(f_hat.head<2>().norm(), 0.02 * std::abs(expected));
    // Feedforward cancels it: no static sag (within the noise, 1e-5 m legs).
    const Vector6d pose =
        MeanFrom(s, 6.0, [](const Sample& x) { return Eigen::VectorXd(x.chi.head<6>()); });
    const Vector6d home = PlatformModel(c.platform).home();
    EXPECT_LE((pose - home).norm(), 1e-4) << "ratio " << ratio;
  }
}

TEST(DesignModel, StaticSagWithoutFeedforwardMatchesTheLinearGain) {
  for (double ratio : {0.98, 1.02}) {
    ScenarioConfig c;
    const std::vector<Sample> s = RunMassError(ratio, false, &c);
    const double z =
        MeanFrom(s, 6.0, [](const Sample& x) { return Eigen::VectorXd::Constant(1, x.chi(2)); })(0);
    // Per axis the design closed loop is m_d (q̈ − (λ₁+λ₂) q̇ + λ₁λ₂ q) =
    // wrench error; at rest the legs' K δz must supply (m_d − m_t) g less
    // than u₀: sag = (m_t − m_d) g / (λ₁ λ₂ m_d). Linear regime (≈ 3 cm).
    const double l1l2 = c.controller.poles[0] * c.controller.poles[1];
    const double sag =
        (c.platform.mass - c.design->mass) * c.platform.gravity / (l1l2 * c.design->mass);
    const double measured_sag = c.platform.home[2] - z;
    EXPECT_NEAR(measured_sag, sag, 0.05 * std::abs(sag)) << "ratio " << ratio;
  }
}

TEST(DesignModel, DefaultsToThePlatformBitForBit) {
  ScenarioConfig a = Unloaded(true);
  a.duration = 0.5;
  ScenarioConfig b = a;
  b.design = b.platform;
  const std::vector<Sample> sa = RunAndRecord(a), sb = RunAndRecord(b);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t k = 0; k < sa.size(); ++k) {
    ASSERT_EQ(sa[k].chi, sb[k].chi) << k;
    ASSERT_EQ(sa[k].u, sb[k].u) << k;
  }
}

TEST(Sensors, QuantisedLegLengthsLieOnTheGrid) {
  const PlatformModel model;
  SensorOptions options;
  options.leg_length_resolution = 1e-4;
  SensorSimulator sensors(model, options, 7);
  Vector12d chi = Vector12d::Zero();
  chi.head<6>() = model.home();
  for (int k = 0; k < 200; ++k) {
    chi(2) = 1.0 + 1e-6 * k;  // sweep through several quanta
    const Vector9d y = sensors.Measure(chi, Vector3d(0.1, 0, 0));
    const Vector6d l = CalcLegLengths(model, chi.head<6>());
    for (int i = 0; i < 6; ++i) {
      const double steps = y(i) / options.leg_length_resolution;
      // On the grid to rounding of the product res·n (n ~ 1e4: ~1e-12).
      EXPECT_NEAR(steps, std::round(steps), 1e-9);
      // Within half a quantum of the noisy length (σ = 1e-5 ≪ res: 6σ).
      EXPECT_LE(std::abs(y(i) - l(i)), 0.5 * options.leg_length_resolution + 6e-5);
    }
  }
  // The point channels are not quantised: not on the grid in general.
  const Vector9d y = sensors.Measure(chi, Vector3d(0.123456789, 0, 0));
  EXPECT_GT(std::abs(y(6) / 1e-4 - std::round(y(6) / 1e-4)), 1e-6);
}

TEST(Sensors, DelayShiftsTheMeasurementsByExactlyDSamples) {
  const PlatformModel model;
  for (int d : {1, 3}) {
    SensorOptions immediate, delayed;
    delayed.delay = d;
    SensorSimulator a(model, immediate, 11), b(model, delayed, 11);  // same seed
    std::vector<Vector9d> ya, yb;
    Vector12d chi = Vector12d::Zero();
    chi.head<6>() = model.home();
    for (int k = 0; k < 20; ++k) {
      chi(0) = 0.01 * k;  // a different truth every sample
      ya.push_back(a.Measure(chi, Vector3d(0.1 * k, 0, 0)));
      yb.push_back(b.Measure(chi, Vector3d(0.1 * k, 0, 0)));
    }
    for (int k = 0; k < 20; ++k) {
      EXPECT_EQ(yb[k], ya[std::max(0, k - d)]) << "d " << d << " k " << k;
    }
  }
}

TEST(Sensors, DelayedClosedLoopSeesTheTruthOfDSamplesAgo) {
  ScenarioConfig c;
  c.duration = 2.5;  // through the force step at 2 s
  c.sensors.leg_length_std = 0;
  c.sensors.point_std = 0;
  c.sensors.delay = 4;
  c.monitor.nis_limit = 1e300;  // exact but late measurements: the NIS is huge, by design
  const std::vector<Sample> s = RunAndRecord(c);
  const PlatformModel model(c.platform);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const std::size_t j = k >= 4 ? k - 4 : 0;
    const Vector6d l = CalcLegLengths(model, s[j].chi.head<6>());
    ASSERT_EQ(Vector6d(s[k].y.head<6>()), l) << k;
  }
}

TEST(ActuatorLag, SampledStepMatchesTheAnalyticResponse) {
  const double tau = 0.05, dt = 1e-3;
  const Vector6d u0 = Vector6d::Constant(2.0), u1 = Vector6d::LinSpaced(-1.0, 4.0);
  ActuatorLag lag(tau, u0);
  for (int k = 1; k <= 300; ++k) {
    // Within the sample, at its middle, and at its end (the next state).
    const LaggedInput in = lag.Hold(u1, (k - 1) * dt);
    const double t_mid = (k - 0.5) * dt;
    const Vector6d exact_mid = u1 + (u0 - u1) * std::exp(-t_mid / tau);
    EXPECT_LE((in.At(t_mid) - exact_mid).cwiseAbs().maxCoeff(), 1e-12);
    lag.Advance(u1, dt);
    const Vector6d exact = u1 + (u0 - u1) * std::exp(-k * dt / tau);
    // 300 compositions of e^{−Δt/τ}: a few hundred ulps at most.
    EXPECT_LE((lag.output() - exact).cwiseAbs().maxCoeff(), 1e-12) << k;
  }
}

// The plant under the lagged input against an independent integration of
// the lag as six extra states: classical RK4 of [χ; u] with τ u̇ = u_cmd − u.
TEST(ActuatorLag, PlantMatchesTheLagIntegratedAsExtraStates) {
  const PlatformModel model;
  const double tau = 0.04, dt = 1e-3;
  Vector12d chi0 = Vector12d::Zero();
  chi0.head<6>() = model.home();
  const Vector6d u0 = CalcHoverForces(model, model.home());
  Vector6d u_cmd = u0;
  u_cmd(0) += 3.0;  // a step on leg 1: the platform tilts and rises
  PlantOptions options;
  options.rtol = 1e-12;
  options.atol = 1e-14;
  CvodePlant plant(model, options, chi0, 0.0);
  ActuatorLag lag(tau, u0);
  ExternalLoad load;
  load.force = [](double) { return Vector3d::Zero(); };
  load.point = [](double) { return Vector3d::Zero(); };

  using V18 = Vec<double, 18>;
  auto rhs = [&](const V18& x) {
    V18 dx;
    dx.head<12>() = CalcStateDerivative(model, Vector12d(x.head<12>()), Vector6d(x.tail<6>()),
                                        Vector3d::Zero(), Vector3d::Zero());
    dx.tail<6>() = (u_cmd - x.tail<6>()) / tau;
    return dx;
  };
  V18 x;
  x << chi0, u0;
  const int substeps = 20;  // h = 50 µs: RK4 error ~ (h/τ)⁵ per step ≪ 1e-9
  const double h = dt / substeps;
  double max_motion = 0, max_error = 0;
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(plant.Advance((k + 1) * dt, lag.Hold(u_cmd, k * dt), load).ok());
    lag.Advance(u_cmd, dt);
    for (int i = 0; i < substeps; ++i) {
      const V18 k1 = rhs(x), k2 = rhs(x + 0.5 * h * k1), k3 = rhs(x + 0.5 * h * k2),
                k4 = rhs(x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    max_motion = std::max(max_motion, (x.head<12>() - chi0).cwiseAbs().maxCoeff());
    max_error = std::max(max_error, (plant.state() - x.head<12>()).cwiseAbs().maxCoeff());
    EXPECT_LE((lag.output() - x.tail<6>()).cwiseAbs().maxCoeff(), 1e-9);
  }
  // The motion relative to its size: 1e-6 (CVODE at rtol 1e-12 and RK4 at
  // h = 50 µs are both ≲ 1e-9 of it).
  EXPECT_GT(max_motion, 1e-3);
  EXPECT_LE(max_error, 1e-6 * max_motion);
}

TEST(ActuatorLag, ZeroTimeConstantIsTheIdealActuatorBitForBit) {
  const PlatformModel model;
  Vector12d chi0 = Vector12d::Zero();
  chi0.head<6>() = model.home();
  Vector6d u = CalcHoverForces(model, model.home());
  u(2) += 1.0;
  ExternalLoad load;
  load.force = [](double) { return Vector3d::Zero(); };
  load.point = [](double) { return Vector3d::Zero(); };
  CvodePlant a(model, PlantOptions{}, chi0, 0.0), b(model, PlantOptions{}, chi0, 0.0);
  ActuatorLag ideal(0.0, Vector6d::Zero());
  for (int k = 0; k < 50; ++k) {
    ASSERT_TRUE(a.Advance((k + 1) * 1e-3, u, load).ok());
    ASSERT_TRUE(b.Advance((k + 1) * 1e-3, ideal.Hold(u, k * 1e-3), load).ok());
    ideal.Advance(u, 1e-3);
    ASSERT_EQ(a.state(), b.state());
  }
  EXPECT_EQ(ideal.output(), u);
}

}  // namespace
}  // namespace stewart
