// Integral action in the closed loop (doc/model.md "Integral action"): the
// integrator against a leg force limit, with and without the conditional
// integration, and the steady error under a design-model error.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "stewart/sim/closed_loop.h"

namespace stewart {
namespace {

// A push the integrator must carry (feedforward off) under a leg force limit
// that holds it in the steady state but clips the transient: 6 N down at the
// origin from 1 s on, each leg limited to 3.9 N (the hover force is 2.63 N,
// the push needs 3.65 N in the steady state and up to 4.3 N in the
// transient). Faster poles (−6, −8; integral −3) than the paper's keep the
// platform within reach: with (−2, −3) the sag under the clipped legs grows
// until B(q) turns singular, with or without the scheme.
ScenarioConfig SaturatedPush(bool anti_windup) {
  ScenarioConfig c;
  c.duration = 4.0;
  c.controller.integral = true;
  c.controller.feedforward = false;
  c.controller.poles = {-6.0, -8.0};
  c.controller.integral_pole = -3.0;
  c.controller.anti_windup = anti_windup;
  c.force.vector = Vector3d(0, 0, -6.0);
  c.force.on = 1.0;
  c.force.off = 6.0;  // past the end: a push longer than the run
  c.force.point.position = Vector3d::Zero();
  c.actuator.force_limit = 3.9;
  return c;
}

struct PushOutcome {
  bool ok = false;
  long saturated = 0;
  double sag = 0;         // m, the largest z below home
  double overshoot = 0;   // m, the largest z above home after the sag (while pushed down)
  double peak_xi_z = 0;   // m·s, the largest |ξ_z|
  double final_xi_z = 0;  // m·s, ξ_z at the end (what holding the push needs)
};

PushOutcome RunPush(bool anti_windup) {
  ClosedLoop loop(SaturatedPush(anti_windup));
  const double z_home = loop.config().platform.home[2];
  PushOutcome out;
  while (!loop.done()) {
    if (!loop.Step().ok()) break;
    const double dz = loop.sample().chi(state::kPosition + 2) - z_home;
    out.sag = std::max(out.sag, -dz);
    if (loop.sample().t > 1.5) out.overshoot = std::max(out.overshoot, dz);
    const double xi_z = loop.controller().integrator_state()(2);
    out.peak_xi_z = std::max(out.peak_xi_z, std::abs(xi_z));
    out.final_xi_z = xi_z;
  }
  out.ok = loop.status().ok();
  out.saturated = loop.saturated_samples();
  return out;
}

TEST(IntegralActionLoop, ConditionalIntegrationPreventsWindUp) {
  const PushOutcome with = RunPush(true);
  const PushOutcome without = RunPush(false);
  ASSERT_TRUE(with.ok);
  ASSERT_TRUE(without.ok);
  std::printf(
      "with the scheme: %ld clipped samples, sag %.1f mm, overshoot %.2f mm, peak ξz %.4f"
      " m·s (end %.4f)\nwithout:         %ld clipped samples, sag %.1f mm, overshoot %.2f"
      " mm, peak ξz %.4f m·s (end %.4f)\n",
      with.saturated, 1e3 * with.sag, 1e3 * with.overshoot, with.peak_xi_z, with.final_xi_z,
      without.saturated, 1e3 * without.sag, 1e3 * without.overshoot, without.peak_xi_z,
      without.final_xi_z);
  // The limit binds for a long stretch in both runs (the sag is its doing).
  EXPECT_GT(with.saturated, 300);
  EXPECT_GT(with.sag, 0.05);
  // With the scheme the integrator never holds more than the push needs
  // (its value at the end, the push still on) by more than 5 %, and the
  // platform comes back without passing home by more than 1 mm (measured:
  // no overshoot at all).
  EXPECT_LE(with.peak_xi_z, 1.05 * std::abs(with.final_xi_z));
  EXPECT_LT(with.overshoot, 1e-3);
  // Without it the integrator winds up while the legs are clipped and
  // throws the platform tens of millimetres past home (measured 47 mm).
  EXPECT_GT(without.peak_xi_z, 1.5 * std::abs(without.final_xi_z));
  EXPECT_GT(without.overshoot, 0.02);
}

// Steady errors over the last 2 s of 10 s at rest under a design mass 3 %
// heavier than the plant, feedforward off: of the estimate q̂ (what the
// integrator regulates) and of the true pose.
struct SteadyErrors {
  bool ok = false;
  double estimate_position = 0, estimate_angle = 0;  // RMS |q̂ − home| (m, rad)
  double true_position = 0;                          // RMS |t − t_home| (m)
};

SteadyErrors RunMassError(bool integral) {
  ScenarioConfig c;
  c.duration = 10.0;
  c.design = c.platform;
  c.design->mass = 1.03 * c.platform.mass;
  c.controller.feedforward = false;
  c.controller.integral = integral;
  c.force.vector.setZero();
  c.monitor.nis_limit = 1e12;  // the model error's NIS is not the subject here
  ClosedLoop loop(c);
  const Vector6d home = Eigen::Map<const Vector6d>(c.platform.home.data());
  SteadyErrors e;
  double sum_p = 0, sum_a = 0, sum_t = 0;
  long n = 0;
  while (!loop.done()) {
    if (!loop.Step().ok() || loop.sample().t < 8.0) continue;
    const Vector6d d_hat = loop.sample().x_hat.head<6>() - home;
    sum_p += d_hat.head<3>().squaredNorm();
    sum_a += d_hat.tail<3>().squaredNorm();
    sum_t += (loop.sample().chi.head<3>() - home.head<3>()).squaredNorm();
    ++n;
  }
  e.ok = loop.status().ok() && n > 0;
  e.estimate_position = std::sqrt(sum_p / n);
  e.estimate_angle = std::sqrt(sum_a / n);
  e.true_position = std::sqrt(sum_t / n);
  return e;
}

TEST(IntegralActionLoop, RemovesTheSteadyErrorOfAMassError) {
  const SteadyErrors without = RunMassError(false);
  const SteadyErrors with = RunMassError(true);
  ASSERT_TRUE(without.ok);
  ASSERT_TRUE(with.ok);
  std::printf(
      "steady errors without integral action: q̂ %.3g m, %.3g rad; true %.3g m\n"
      "with:                                  q̂ %.3g m, %.3g rad; true %.3g m\n",
      without.estimate_position, without.estimate_angle, without.true_position,
      with.estimate_position, with.estimate_angle, with.true_position);
  // Without it the platform rises by (m_d − m_t) g / (λ₁ λ₂ m_d) = 47.6 mm
  // in the linear regime (measured 48.5 mm: B(q) changes over 5 cm).
  const double rise = 0.03 * 1.5 * 9.81 / (6 * 1.03 * 1.5);
  EXPECT_NEAR(without.true_position, rise, 0.05 * rise);
  // With it the estimate sits at home to its noise (measured 4e-6 m and
  // 6e-6 rad; 5e-5 is ten times that), and the true pose within the
  // filter's own bias under the model error (measured 0.18 mm).
  EXPECT_LT(with.estimate_position, 5e-5);
  EXPECT_LT(with.estimate_angle, 5e-5);
  EXPECT_LT(with.true_position, 1e-3);
}

}  // namespace
}  // namespace stewart
