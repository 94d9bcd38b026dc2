// Reference trajectories, reference feedforward and the initial state
// (doc/model.md "Force profiles, initial state, reference trajectories"),
// checked against independent computations: finite differences of the
// reference, the plant's own dynamics, and the closed loop's transfer
// function E/Q_ref = s² / (s² − (λ₁+λ₂) s + λ₁λ₂) in the linear regime.
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "stewart/control/controller.h"
#include "stewart/control/reference_feedforward.h"
#include "stewart/model/dynamics.h"
#include "stewart/model/linearization.h"
#include "stewart/sim/closed_loop.h"
#include "stewart/sim/metrics.h"
#include "stewart/sim/reference.h"

#include "sample_recorder.h"

namespace stewart {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Amplitude of A sin(ωt) + B cos(ωt) + C fitted by least squares to (t, e)
// for t ≥ from.
double FitAmplitude(const std::vector<Sample>& samples, double from, double w,
                    double (*error)(const Sample&)) {
  std::vector<const Sample*> used;
  for (const Sample& s : samples) {
    if (s.t >= from) used.push_back(&s);
  }
  Eigen::MatrixXd X(used.size(), 3);
  Eigen::VectorXd y(used.size());
  for (std::size_t i = 0; i < used.size(); ++i) {
    X(i, 0) = std::sin(w * used[i]->t);
    X(i, 1) = std::cos(w * used[i]->t);
    X(i, 2) = 1;
    y(i) = error(*used[i]);
  }
  const Eigen::Vector3d c = X.colPivHouseholderQr().solve(y);
  return std::hypot(c(0), c(1));
}

ScenarioConfig QuietConfig() {
  ScenarioConfig c;
  c.force.vector = Vector3d::Zero();  // no external load: the loop is linear about home
  return c;
}

TEST(Reference, SinusoidDerivativesAreThoseOfItsPose) {
  ReferenceOptions o;
  o.path = ReferenceOptions::Path::kSinusoid;
  o.amplitude << 0.01, -0.02, 0.03, 0.1, 0.2, -0.3;
  o.phase << 0, 0.5, 1, 1.5, 2, 2.5;
  o.frequency = 0.7;
  const Vector6d home = (Vector6d() << 0, 0, 1, 0, 0, 0).finished();
  const ReferenceTrajectory ref(o, home);
  const double t = 0.83, h = 1e-5;
  const ReferencePoint p = ref.At(t), a = ref.At(t - h), b = ref.At(t + h);
  // Central differences: the linear velocity is dq/dt, ω = E(θ)θ̇ (θ̇ from the
  // poses), the acceleration is d(twist)/dt. O(h²) ≈ 1e-10 relative.
  const Vector6d q_dot = (b.q - a.q) / (2 * h);
  EXPECT_LT((p.twist.head<3>() - q_dot.head<3>()).norm(), 1e-8);
  EXPECT_LT(
      (p.twist.tail<3>() - CalcAngularVelocityMap<double>(p.q.tail<3>()) * q_dot.tail<3>()).norm(),
      1e-8);
  EXPECT_LT((p.acceleration - (b.twist - a.twist) / (2 * h)).norm(), 1e-7);
  EXPECT_LT((p.q - home -
             o.amplitude.cwiseProduct((2 * kPi * o.frequency * t + o.phase.array()).sin().matrix()))
                .norm(),
            1e-15);
}

TEST(Reference, ProfilePassesThroughItsKnotsWithContinuousVelocity) {
  auto table = std::make_shared<PoseTable>();
  table->t = {0.0, 0.5, 1.25, 2.0};
  for (int i = 0; i < 4; ++i) {
    Vector6d q;
    q << 0.01 * i, 0, 1 + 0.02 * i * i, 0.05 * std::sin(i), 0, 0;
    table->q.push_back(q);
  }
  ReferenceOptions o;
  o.path = ReferenceOptions::Path::kProfile;
  o.profile = table;
  const ReferenceTrajectory ref(o, Vector6d::Zero());
  for (std::size_t i = 0; i < table->t.size(); ++i) {
    EXPECT_LT((ref.At(table->t[i]).q - table->q[i]).norm(), 1e-15) << i;
  }
  const double eps = 1e-9;
  for (double knot : {0.5, 1.25}) {
    // Velocity continuous at interior knots (the acceleration may jump).
    EXPECT_LT((ref.At(knot - eps).twist - ref.At(knot + eps).twist).norm(), 1e-6) << knot;
  }
  // Held outside, at rest, with the velocity going to zero at the ends.
  EXPECT_LT((ref.At(-1).q - table->q.front()).norm(), 1e-15);
  EXPECT_LT((ref.At(5).q - table->q.back()).norm(), 1e-15);
  EXPECT_LT(ref.At(2.0 - eps).twist.norm(), 1e-6);
  // Velocity is the derivative of the interpolated pose.
  const double t = 0.9, h = 1e-6;
  EXPECT_LT(
      (ref.At(t).twist.head<3>() - (ref.At(t + h).q - ref.At(t - h).q).head<3>() / (2 * h)).norm(),
      1e-8);
}

TEST(ReferenceFeedforward, ThePlantThenAcceleratesAsTheReference) {
  // With u = u₀ + u_ref and no load, the plant's own dynamics must give the
  // reference's acceleration and angle rates: w_ref inverts them.
  const PlatformModel model{PlatformParameters{}};
  const Vector6d u0 = CalcHoverForces(model, model.home());
  Vector6d q, twist, acc;
  q << 0.02, -0.01, 1.05, 0.1, -0.05, 0.2;
  twist << 0.1, 0.05, -0.2, 0.3, -0.4, 0.25;
  acc << 0.5, -0.3, 1.2, -2.0, 1.5, 0.7;
  const Vector6d u_ref = CalcReferenceFeedforward(model, u0, q, twist, acc);
  Vector12d chi;
  chi << q, twist;
  const Vector12d chi_dot =
      CalcStateDerivative(model, chi, Vector6d(u0 + u_ref), Vector3d::Zero(), Vector3d::Zero());
  EXPECT_LT((chi_dot.tail<6>() - acc).norm(), 1e-10);
  EXPECT_LT((chi_dot.head<3>() - twist.head<3>()).norm(), 1e-15);
  // At home at rest it is zero: the hover forces already hold the platform.
  EXPECT_LT(
      CalcReferenceFeedforward(model, u0, model.home(), Vector6d::Zero(), Vector6d::Zero()).norm(),
      1e-12);
}

// The tracking error of the linearised closed loop at s = jω for a unit
// reference on pose axis `axis`: with χ̇ = Aχ + D K (χ − χ_ref) about the
// operating point, e = χ_ref − χ obeys ė = (A + DK) e + (χ̇_ref − A χ_ref), so
// e(jω) = (jωI − A − DK)⁻¹ (jωI − A) χ_ref(jω), χ_ref = [q̂; jω q̂].
std::complex<double> LinearError(const ScenarioConfig& c, int axis, double w) {
  const PlatformModel model(c.platform);
  const LinearController controller(model, c.controller);
  const PlantJacobians jac = LinearizeAtOperatingPoint(model);
  using Cmat = Eigen::Matrix<std::complex<double>, 12, 12>;
  using Cvec = Eigen::Matrix<std::complex<double>, 12, 1>;
  const std::complex<double> s(0, w);
  const Cmat closed = (jac.A + jac.D * controller.K()).cast<std::complex<double>>();
  const Cmat I = Cmat::Identity();
  Cvec chi_ref = Cvec::Zero();
  chi_ref(axis) = 1;
  chi_ref(6 + axis) = s;
  const Cvec e =
      (s * I - closed).partialPivLu().solve((s * I - jac.A.cast<std::complex<double>>()) * chi_ref);
  return e(axis);
}

// Linear regime (1 mm in z, 1 mrad in θx, no load), pole placement at
// (−2, −3). Each axis obeys ë − (λ₁+λ₂)ė + λ₁λ₂e = q̈_ref − a q_ref, a the
// axis' stiffness of the hover forces (the A₂₁ block of the linearisation:
// B(q) turns with the pose), so |E/Q_ref| = |s²/(s² − (λ₁+λ₂)s + λ₁λ₂)|
// where ω² ≫ |a| (above 1 Hz here) and the full linear model's error
// elsewhere (at 0.5 Hz a moves it by ~13 %). The 3 % covers the 1 ms zero-
// order hold (phase lag ωΔt/2), the filter's estimation error, the
// nonlinearity at these amplitudes (≪ 1 %) and, for the s² formula, a/ω².
TEST(ReferenceTracking, ErrorAmplitudeIsTheClosedLoopsTransferFunction) {
  for (double frequency : {0.5, 1.5, 3.0}) {
    SCOPED_TRACE(frequency);
    ScenarioConfig c = QuietConfig();
    c.duration = 6;
    c.reference.path = ReferenceOptions::Path::kSinusoid;
    c.reference.frequency = frequency;
    c.reference.amplitude << 0, 0, 1e-3, 1e-3, 0, 0;
    SampleRecorder trace;
    ASSERT_TRUE(RunClosedLoop(c, &trace).status.ok());
    const double w = 2 * kPi * frequency;
    const double l1 = c.controller.poles[0], l2 = c.controller.poles[1];
    const std::complex<double> s(0, w);
    const double gain = std::abs(s * s / (s * s - (l1 + l2) * s + l1 * l2));
    // After 3 s the transients (e^{−2t}) are below 0.3 % of the start.
    const double ez =
        FitAmplitude(trace.samples, 3.0, w, [](const Sample& x) { return x.q_ref(2) - x.chi(2); }) /
        1e-3;
    const double ex =
        FitAmplitude(trace.samples, 3.0, w, [](const Sample& x) { return x.q_ref(3) - x.chi(3); }) /
        1e-3;
    const double linear_z = std::abs(LinearError(c, 2, w));
    const double linear_x = std::abs(LinearError(c, 3, w));
    EXPECT_NEAR(ez, linear_z, 0.03 * linear_z);
    EXPECT_NEAR(ex, linear_x, 0.03 * linear_x);
    if (frequency > 1) {
      EXPECT_NEAR(ez, gain, 0.03 * gain);
      EXPECT_NEAR(ex, gain, 0.03 * gain);
    }
    std::printf("f = %.1f Hz: |e_z| %.4f, |e_θx| %.4f; linear model %.4f, %.4f; s² formula %.4f\n",
                frequency, ez, ex, linear_z, linear_x, gain);
  }
}

// With the reference feedforward and a start on the reference, a 1 cm,
// 0.5 Hz sinusoid in z is followed within 1 % RMS, for every seed. The load
// feedforward is off here: with no external load it can only feed the force
// estimate's start-up noise back (f̂ leaves its broad 1 N prior in the first
// ~0.2 s), which pushes x and y by a seed-dependent 0.2–2 % of the amplitude
// (measured over seeds 1–8: 0.25 … 2.0 %; doc/model.md "Force profiles,
// initial state, reference trajectories"). What is left without it is the
// zero-order hold (ωΔt/2 ≈ 0.16 % at the peak) and the filter's noise:
// measured 0.07–0.11 %.
TEST(ReferenceTracking, FeedforwardFollowsACentimetreSinusoidWithinOnePercent) {
  ScenarioConfig c = QuietConfig();
  c.duration = 6;
  c.reference.path = ReferenceOptions::Path::kSinusoid;
  c.reference.frequency = 0.5;
  c.reference.amplitude << 0, 0, 0.01, 0, 0, 0;
  c.controller.reference_feedforward = true;
  c.controller.feedforward = false;
  const PlatformModel model(c.platform);
  const ReferencePoint start = ReferenceTrajectory(c.reference, model.home()).At(0);
  c.initial.pose = start.q;
  c.initial.twist = start.twist;
  c.initial.filter_from_truth = true;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    c.seed = seed;
    MetricsAccumulator metrics(model.home(), c.steady_from);
    ASSERT_TRUE(RunClosedLoop(c, &metrics).status.ok());
    EXPECT_LE(metrics.Result().rms_tracking_position_error, 0.01 * 0.01) << "seed " << seed;
  }

  // Without it the error is the transfer function's (~69 % at 0.5 Hz).
  c.seed = 1;
  c.controller.reference_feedforward = false;
  MetricsAccumulator without(model.home(), c.steady_from);
  ASSERT_TRUE(RunClosedLoop(c, &without).status.ok());
  EXPECT_GT(without.Result().rms_tracking_position_error, 0.2 * 0.01);
}

TEST(InitialState, PlantStartsThereAndTheFilterFromItsPriorUnlessTold) {
  ScenarioConfig c = QuietConfig();
  c.duration = 0.01;
  c.initial.pose << 0.01, 0, 1.02, 0.03, 0, 0;
  c.initial.twist << 0, 0.1, 0, 0, 0, 0.2;
  const PlatformModel model(c.platform);
  for (bool from_truth : {false, true}) {
    SCOPED_TRACE(from_truth);
    c.initial.filter_from_truth = from_truth;
    SampleRecorder trace;
    ASSERT_TRUE(RunClosedLoop(c, &trace).status.ok());
    const Sample& first = trace.samples.front();
    EXPECT_EQ(first.chi.head<6>(), c.initial.pose);
    EXPECT_EQ(first.chi.tail<6>(), c.initial.twist);
    // The first update moves the pose estimate towards the legs' measurement,
    // but the prior velocity (unmeasured) stays where the filter started.
    const Vector6d expected_twist = from_truth ? c.initial.twist : Vector6d::Zero();
    EXPECT_LT((first.x_hat.segment<6>(6) - expected_twist).norm(), 1e-3);
    if (from_truth) {
      EXPECT_LT((first.x_hat.head<6>() - c.initial.pose).norm(), 1e-4);
    }
  }
}

TEST(InitialState, HoldAtHomeIsTheDefaultAndQrefIsHome) {
  ScenarioConfig c;
  c.duration = 0.01;
  SampleRecorder trace;
  ASSERT_TRUE(RunClosedLoop(c, &trace).status.ok());
  const PlatformModel model(c.platform);
  for (const Sample& s : trace.samples) EXPECT_EQ(s.q_ref, model.home());
  EXPECT_EQ(trace.samples.front().chi.head<6>(), model.home());
}

}  // namespace
}  // namespace stewart
