#include "stewart/sim/cvode_plant.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "eigen_matrix_compare.h"
#include "stewart/model/dynamics.h"

namespace stewart {
namespace {

using test::MatrixNear;
using Method = PlantOptions::Method;

constexpr double kSample = 1e-3;  // s, the controller's sample period
constexpr double kPi = 3.14159265358979323846;

Vector12d HomeAtRest(const PlatformModel& model) {
  Vector12d chi = Vector12d::Zero();
  chi.head<6>() = model.home();
  return chi;
}

PlantOptions DefaultOptions(Method method) {
  PlantOptions options;
  options.method = method;
  return options;
}

// Why the accuracy tolerances below scale with the number of restarts: every
// Advance re-initialises CVODE, which then starts again at order 1 with a
// step whose local error is ~rtol·|χ| (|χ| ≈ 1.4, the height). The restarts'
// errors add up, so a run of N samples has a global error of order N·rtol
// rather than rtol (measured over 1 s at rtol 1e-10: ~1.5e-7 BDF, ~3e-8 Adams
// restarting every 1 ms, against ~5e-10 for a single Advance).
PlantOptions TightOptions(Method method) {
  PlantOptions options;
  options.method = method;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  return options;
}

ExternalLoad ConstantLoad(const Vector3d& f, const Vector3d& r) {
  return ExternalLoad{[f](double) { return f; }, [r](double) { return r; }, {}};
}

// A smooth force on a point circling the platform origin: exercises the time
// dependence of both f and r.
ExternalLoad MovingLoad() {
  return ExternalLoad{
      [](double t) { return Vector3d(0.5 * std::sin(3 * t), 0.3 * std::cos(2 * t), 1 + 0.2 * t); },
      [](double t) { return Vector3d(0.1 * std::cos(t), 0.1 * std::sin(t), 0.02); },
      {}};
}

// u₀ plus a smooth perturbation of ±0.5 N, different in every leg, sampled at t.
Vector6d PerturbedInput(const Vector6d& u0, double t) {
  Vector6d u = u0;
  for (int i = 0; i < kLegs; ++i) u(i) += 0.5 * std::sin(2 * kPi * 1.3 * t + i);
  return u;
}

// Classical fixed-step RK4 on CalcStateDerivative over [t_a, t_b] with u held
// constant, the load evaluated like the plant does: never at t_b itself, so a
// jump at t_b belongs to the next interval.
Vector12d Rk4(const PlatformModel& model, Vector12d chi, const Vector6d& u,
              const ExternalLoad& load, double t_a, double t_b, int steps) {
  const double h = (t_b - t_a) / steps;
  const double t_last = std::nextafter(t_b, t_a);
  auto f = [&](double t, const Vector12d& x) {
    const double tl = std::min(t, t_last);
    return CalcStateDerivative(model, x, u, load.force(tl), load.point(tl));
  };
  for (int k = 0; k < steps; ++k) {
    const double t = t_a + k * h;
    const Vector12d k1 = f(t, chi);
    const Vector12d k2 = f(t + h / 2, chi + h / 2 * k1);
    const Vector12d k3 = f(t + h / 2, chi + h / 2 * k2);
    const Vector12d k4 = f(t + h, chi + h * k3);
    chi += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return chi;
}

TEST(PlantOptions, ValidateRejectsBadTolerancesNamingTheField) {
  for (double bad : {0.0, -1e-8, std::nan(""), std::numeric_limits<double>::infinity()}) {
    PlantOptions options;
    options.rtol = bad;
    try {
      options.Validate();
      ADD_FAILURE() << "rtol = " << bad << " accepted";
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.field(), "plant.rtol");
      EXPECT_NE(std::string(e.what()).find("plant.rtol"), std::string::npos);
    }
  }
  PlantOptions options;
  options.atol = 0;
  EXPECT_THROW(options.Validate(), InvalidParameter);
  options = {};
  options.max_steps = 0;
  EXPECT_THROW(options.Validate(), InvalidParameter);
  EXPECT_NO_THROW(PlantOptions{}.Validate());
  // The plant validates on construction.
  const PlatformModel model;
  options = {};
  options.rtol = -1;
  EXPECT_THROW(CvodePlant(model, options, HomeAtRest(model), 0), InvalidParameter);
}

// Largest real part among the eigenvalues of ∂χ̇/∂χ at (chi, u), no load,
// from a central-difference Jacobian.
double LargestGrowthRate(const PlatformModel& model, const Vector12d& chi, const Vector6d& u) {
  constexpr double kStep = 1e-6;  // m, rad, m/s, rad/s: central differences, error ~1e-12
  Matrix12d jacobian;
  for (int j = 0; j < state::kPlantSize; ++j) {
    Vector12d plus = chi, minus = chi;
    plus(j) += kStep;
    minus(j) -= kStep;
    jacobian.col(j) = (CalcStateDerivative(model, plus, u, Vector3d::Zero(), Vector3d::Zero()) -
                       CalcStateDerivative(model, minus, u, Vector3d::Zero(), Vector3d::Zero())) /
                      (2 * kStep);
  }
  return Eigen::EigenSolver<Matrix12d>(jacobian).eigenvalues().real().maxCoeff();
}

TEST(PlantHover, StaysAtHomeForTenSeconds) {
  // Open loop, constant leg forces make home a saddle: ∂χ̇/∂χ has a real
  // eigenvalue λ ≈ 3 s⁻¹. The rounding residual r = |χ̇(home)| ≈ 1e-15 of
  // u₀ is a constant push on that mode, whose exact response ẍ = λ²x + r is
  // x(t) = r/λ²·(cosh λt − 1): 2e-10 at 5 s but 8e-4 at 10 s. So the pose
  // holds 1e-9 only while that physical growth is below it (t ≤ 5 s), and
  // after that the plant must add no drift of its own: it stays within the
  // envelope. kEnvelopeSafety = 10 covers the projection of r on the
  // unstable mode (the measured ratio to the envelope is ≈ 0.2).
  constexpr double kPoseTol = 1e-9;  // m and rad, for t ≤ kHoldTime
  constexpr double kHoldTime = 5.0;  // s
  constexpr double kEnvelopeSafety = 10;
  const PlatformModel model;
  const Vector6d u0 = CalcHoverForces(model, model.home());
  const Vector12d home = HomeAtRest(model);
  const double residual = CalcStateDerivative(model, home, u0, Vector3d::Zero(), Vector3d::Zero())
                              .cwiseAbs()
                              .maxCoeff();
  const double lambda = LargestGrowthRate(model, home, u0);
  ASSERT_GT(lambda, 1.0);  // the saddle this test is written around
  ASSERT_LT(lambda, 5.0);

  const ExternalLoad none = ExternalLoad::None();
  CvodePlant plant(model, PlantOptions{}, home, 0);
  constexpr int kSamples = 10000;
  double max_hold_error = 0, max_envelope_ratio = 0;
  for (int k = 1; k <= kSamples; ++k) {
    const double t = k * kSample;
    const Status status = plant.Advance(t, u0, none);
    ASSERT_TRUE(status.ok()) << status.message;
    const double error = (plant.state().head<6>() - model.home()).cwiseAbs().maxCoeff();
    if (t <= kHoldTime) max_hold_error = std::max(max_hold_error, error);
    const double envelope = residual / (lambda * lambda) * (std::cosh(lambda * t) - 1);
    max_envelope_ratio = std::max(max_envelope_ratio, error / std::max(envelope, kPoseTol));
  }
  EXPECT_DOUBLE_EQ(plant.time(), kSamples * kSample);
  EXPECT_LE(max_hold_error, kPoseTol);
  EXPECT_LE(max_envelope_ratio, kEnvelopeSafety);
}

TEST(PlantForce, InitialAccelerationIsNewtonEuler) {
  // Starting at rest, v(h)/h and ω(h)/h are the mean accelerations over h,
  // which differ from the initial ones by O(h) (the pose moves by O(h²) and
  // the gyroscopic term is O(ω²) = O(h²), so the true error is smaller).
  // 10·h with accelerations of a few m/s² covers the constant generously;
  // the integrator's error (atol 1e-12 on velocities) divided by h is ~1e-8.
  constexpr double kH = 1e-4;                 // s
  constexpr double kDifferenceTol = 10 * kH;  // m/s², rad/s²
  for (Method method : {Method::kBdf, Method::kAdams}) {
    const PlatformModel model;
    const Vector6d u0 = CalcHoverForces(model, model.home());
    const Vector3d f(1, -0.5, 7), r(0.1, 0, 0);
    CvodePlant plant(model, TightOptions(method), HomeAtRest(model), 0);
    const Status status = plant.Advance(kH, u0, ConstantLoad(f, r));
    ASSERT_TRUE(status.ok()) << status.message;
    const Vector3d accel = plant.state().segment<3>(state::kVelocity) / kH;
    const Vector3d alpha = plant.state().segment<3>(state::kAngularVelocity) / kH;
    EXPECT_TRUE(MatrixNear(accel, f / model.mass(), kDifferenceTol));
    // At home θ = 0, so I' = R I Rᵀ = I.
    EXPECT_TRUE(MatrixNear(alpha, model.I_P_inv() * r.cross(f), kDifferenceTol));
    // The force's moment is visibly non-zero, so the check has teeth.
    EXPECT_GT(alpha.norm(), 1.0);
  }
}

TEST(PlantConservation, FreeRigidBodyKeepsEnergyAndAngularMomentum) {
  // Free, torque-free rotation of an asymmetric body: only the integrator's
  // error can change E and L. 10⁴ restarts at rtol 1e-10 (see TightOptions)
  // bound the relative drift by N·rtol = 1e-6 (measured ≈ 1.5e-7 for L with
  // BDF); a wrong gyroscopic term or frame mix-up gives drifts of order 1.
  constexpr double kRelativeDriftTol = 1e4 * 1e-10;
  constexpr double kMaxPitch = 1.2;  // rad: E(θ) is singular at |θy| = π/2
  PlatformParameters p;
  p.gravity = 0;
  p.inertia = {0.2, 0.3, 0.4};
  const PlatformModel model(p);
  Vector12d chi0 = HomeAtRest(model);
  chi0.segment<3>(state::kVelocity) = Vector3d(0.05, -0.03, 0.02);
  // Mostly about the axis of largest inertia (stable spin) with a real
  // wobble, so the body axes move and I' changes over the run.
  chi0.segment<3>(state::kAngularVelocity) = Vector3d(0.4, -0.3, 2.0);
  for (Method method : {Method::kBdf, Method::kAdams}) {
    CvodePlant plant(model, TightOptions(method), chi0, 0);
    const double energy0 = CalcKineticEnergy(model, chi0);
    const Vector3d momentum0 = CalcAngularMomentum(model, chi0);
    const ExternalLoad none = ExternalLoad::None();
    double max_energy_drift = 0, max_momentum_drift = 0, max_pitch = 0, max_wobble = 0;
    for (int k = 1; k <= 10000; ++k) {
      const Status status = plant.Advance(k * kSample, Vector6d::Zero(), none);
      ASSERT_TRUE(status.ok()) << status.message;
      const Vector12d& chi = plant.state();
      max_energy_drift =
          std::max(max_energy_drift, std::abs(CalcKineticEnergy(model, chi) - energy0) / energy0);
      max_momentum_drift =
          std::max(max_momentum_drift,
                   (CalcAngularMomentum(model, chi) - momentum0).norm() / momentum0.norm());
      max_pitch = std::max(max_pitch, std::abs(chi(state::kAngle + 1)));
      max_wobble = std::max(max_wobble, std::abs(chi(state::kAngle)));
    }
    EXPECT_LT(max_pitch, kMaxPitch);
    // Non-trivial motion: the body tilts by a visible angle about x and y.
    EXPECT_GT(max_wobble, 0.05);
    EXPECT_LT(max_energy_drift, kRelativeDriftTol) << static_cast<int>(method);
    EXPECT_LT(max_momentum_drift, kRelativeDriftTol) << static_cast<int>(method);
    // Linear momentum is conserved exactly by the equations (ẗ = 0).
    constexpr double kVelocityTol = 1e-12;  // only rounding of a zero derivative
    EXPECT_TRUE(MatrixNear(plant.state().segment<3>(state::kVelocity),
                           chi0.segment<3>(state::kVelocity), kVelocityTol));
  }
}

void ExpectAgreesWithRk4(Method method) {
  // RK4 at h = 1e-5 s is the reference: its global error ~h⁴·|χ⁽⁵⁾| is
  // below 1e-13 here (halving h changes it by 3e-14). CVODE at rtol 1e-10 /
  // atol 1e-12 restarted 1000 times accumulates ~N·rtol·|χ| (see
  // TightOptions), partly cancelling: measured 5e-8 (BDF), 1e-8 (Adams).
  // An O(h) mistake in the hold or in the load's timing gives ≳1e-6.
  constexpr double kAgreementTol = 1e-7;
  constexpr int kRk4StepsPerSample = 100;  // h = 1e-5 s
  const PlatformModel model;
  const Vector6d u0 = CalcHoverForces(model, model.home());
  const ExternalLoad load = MovingLoad();
  CvodePlant plant(model, TightOptions(method), HomeAtRest(model), 0);
  Vector12d reference = HomeAtRest(model);
  for (int k = 0; k < 1000; ++k) {
    const double t_a = k * kSample, t_b = (k + 1) * kSample;
    const Vector6d u = PerturbedInput(u0, t_a);
    const Status status = plant.Advance(t_b, u, load);
    ASSERT_TRUE(status.ok()) << status.message;
    reference = Rk4(model, reference, u, load, t_a, t_b, kRk4StepsPerSample);
  }
  EXPECT_TRUE(MatrixNear(plant.state(), reference, kAgreementTol));
  // The run really moves: displacement and rotation of several cm / mrad.
  EXPECT_GT((reference.head<6>() - model.home()).norm(), 1e-2);
}

TEST(PlantAccuracy, BdfAgreesWithRk4) { ExpectAgreesWithRk4(Method::kBdf); }
TEST(PlantAccuracy, AdamsAgreesWithRk4) { ExpectAgreesWithRk4(Method::kAdams); }

TEST(PlantAccuracy, ManySamplesEqualOneLongAdvance) {
  // The single Advance is accurate to ~5e-10; the 1000 restarted samples to
  // N·rtol·|χ| ≈ 1.4e-7 (see TightOptions; measured 1.3e-7 BDF, 3e-8 Adams),
  // so their difference is bounded by ~1e-6 with a margin of ~7.
  constexpr double kAgreementTol = 1e3 * 1e-10 * 10;
  const PlatformModel model;
  const Vector6d u = CalcHoverForces(model, model.home());
  const ExternalLoad load = MovingLoad();
  for (Method method : {Method::kBdf, Method::kAdams}) {
    CvodePlant sampled(model, TightOptions(method), HomeAtRest(model), 0);
    for (int k = 1; k <= 1000; ++k) ASSERT_TRUE(sampled.Advance(k * kSample, u, load).ok());
    CvodePlant single(model, TightOptions(method), HomeAtRest(model), 0);
    ASSERT_TRUE(single.Advance(1.0, u, load).ok());
    EXPECT_TRUE(MatrixNear(sampled.state(), single.state(), kAgreementTol));
    EXPECT_EQ(sampled.counters().reinits, 1000);
    EXPECT_EQ(single.counters().reinits, 1);
  }
}

ExternalLoad StepLoad(double t_jump, const Vector3d& before, const Vector3d& after) {
  return ExternalLoad{[=](double t) { return t < t_jump ? before : after; },
                      [](double) { return Vector3d(0.1, 0, 0); },
                      {t_jump}};
}

TEST(PlantDiscontinuity, SplitsAtAJumpInsideTheInterval) {
  // Both runs restart CVODE at the same times from the same states: they
  // agree to rounding; rtol-level is the bound allowed.
  constexpr double kSplitTol = 1e-10;
  constexpr double kJump = 0.0053;
  const PlatformModel model;
  const Vector6d u0 = CalcHoverForces(model, model.home());
  const ExternalLoad load = StepLoad(kJump, Vector3d(0, 0, 0), Vector3d(3, -2, 5));
  for (Method method : {Method::kBdf, Method::kAdams}) {
    CvodePlant one(model, TightOptions(method), HomeAtRest(model), 0);
    ASSERT_TRUE(one.Advance(0.01, u0, load).ok());
    CvodePlant two(model, TightOptions(method), HomeAtRest(model), 0);
    ASSERT_TRUE(two.Advance(kJump, u0, load).ok());
    ASSERT_TRUE(two.Advance(0.01, u0, load).ok());
    EXPECT_TRUE(MatrixNear(one.state(), two.state(), kSplitTol));
    EXPECT_EQ(one.counters().reinits, 2);  // one Advance + one split
    EXPECT_EQ(two.counters().reinits, 2);  // two Advance calls, no split

    // The exact answer, piece by piece (RK4, see ExpectAgreesWithRk4): the
    // jump took effect at 0.0053, neither earlier nor later.
    constexpr double kRk4Tol = 1e-9;  // CVODE's error at rtol 1e-10 over 10 ms
    Vector12d reference = Rk4(model, HomeAtRest(model), u0, load, 0, kJump, 530);
    reference = Rk4(model, reference, u0, load, kJump, 0.01, 470);
    EXPECT_TRUE(MatrixNear(one.state(), reference, kRk4Tol));

    // A piece ending at the jump never sees the value after it.
    CvodePlant before(model, TightOptions(method), HomeAtRest(model), 0);
    ASSERT_TRUE(
        before.Advance(kJump, u0, ConstantLoad(Vector3d::Zero(), Vector3d(0.1, 0, 0))).ok());
    constexpr double kIdenticalTol = 0;  // the same arithmetic on the same values
    CvodePlant stepped(model, TightOptions(method), HomeAtRest(model), 0);
    ASSERT_TRUE(stepped.Advance(kJump, u0, load).ok());
    EXPECT_TRUE(MatrixNear(stepped.state(), before.state(), kIdenticalTol));
  }
}

TEST(PlantFailure, TooMuchWorkIsAStatusAndPrintsNothing) {
  const PlatformModel model;
  const Vector6d u0 = CalcHoverForces(model, model.home());
  PlantOptions options;
  options.max_steps = 1;
  CvodePlant plant(model, options, HomeAtRest(model), 0);
  testing::internal::CaptureStderr();
  const Status status = plant.Advance(10.0, u0, MovingLoad());
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_EQ(status.reason, StopReason::kPlant);
  // "FLAG: CVODE's message", FLAG CVODE's name of its return flag.
  const std::string flag = "CV_TOO_MUCH_WORK: ";
  EXPECT_EQ(status.message.substr(0, flag.size()), flag) << status.message;
  EXPECT_GT(status.message.size(), flag.size()) << status.message;
  EXPECT_GT(status.time, 0.0);
  EXPECT_LT(status.time, 10.0);
  EXPECT_EQ(plant.time(), status.time);
  EXPECT_TRUE(plant.state().allFinite());
  EXPECT_EQ(printed, "");
}

TEST(PlantFailure, NonFiniteInputIsAStatus) {
  for (Method method : {Method::kBdf, Method::kAdams}) {
    const PlatformModel model;
    Vector6d u = CalcHoverForces(model, model.home());
    u(2) = std::nan("");
    CvodePlant plant(model, DefaultOptions(method), HomeAtRest(model), 0);
    testing::internal::CaptureStderr();
    const Status status = plant.Advance(kSample, u, ExternalLoad::None());
    const std::string printed = testing::internal::GetCapturedStderr();
    EXPECT_EQ(status.reason, StopReason::kPlant);
    // A CVODE failure (the right-hand side refused the input), not NON_FINITE_STATE.
    EXPECT_EQ(status.message.substr(0, 3), "CV_") << status.message;
    EXPECT_NE(status.message.find("non-finite"), std::string::npos) << status.message;
    EXPECT_EQ(status.time, 0.0);
    EXPECT_TRUE(MatrixNear(plant.state(), HomeAtRest(model), 0));  // untouched
    EXPECT_EQ(printed, "");
    // A non-finite force is caught the same way.
    ExternalLoad bad = ConstantLoad(Vector3d(std::nan(""), 0, 0), Vector3d::Zero());
    EXPECT_FALSE(plant.Advance(kSample, CalcHoverForces(model, model.home()), bad).ok());
  }
}

TEST(PlantFailure, BadArgumentsThrow) {
  const PlatformModel model;
  CvodePlant plant(model, PlantOptions{}, HomeAtRest(model), 1.0);
  EXPECT_THROW(plant.Advance(0.5, Vector6d::Zero(), ExternalLoad::None()), std::invalid_argument);
  EXPECT_THROW(plant.Advance(2.0, Vector6d::Zero(), ExternalLoad{}), std::invalid_argument);
  Vector12d nan_state = HomeAtRest(model);
  nan_state(0) = std::nan("");
  EXPECT_THROW(plant.Reset(nan_state, 0), InvalidParameter);
  EXPECT_THROW(CvodePlant(model, PlantOptions{}, nan_state, 0), InvalidParameter);
}

TEST(PlantCounters, SumFieldByField) {
  IntegratorCounters a{1, 2, 3, 4, 5, 6, 7, 8};
  const IntegratorCounters b{10, 20, 30, 40, 50, 60, 70, 80};
  a += b;
  const long expected[] = {11, 22, 33, 44, 55, 66, 77, 88};  // in the order of Named()
  const auto named = a.Named();
  ASSERT_EQ(named.size(), 8u);
  for (std::size_t i = 0; i < named.size(); ++i) {
    EXPECT_EQ(named[i].second, expected[i]) << named[i].first;
  }
}

TEST(PlantCounters, AccumulateAcrossReinits) {
  const PlatformModel model;
  const Vector6d u0 = CalcHoverForces(model, model.home());
  const ExternalLoad load = MovingLoad();
  for (Method method : {Method::kBdf, Method::kAdams}) {
    CvodePlant plant(model, DefaultOptions(method), HomeAtRest(model), 0);
    IntegratorCounters last = plant.counters();
    EXPECT_EQ(last.steps, 0);
    EXPECT_EQ(last.reinits, 0);
    for (int k = 1; k <= 5; ++k) {
      ASSERT_TRUE(plant.Advance(k * kSample, PerturbedInput(u0, k * kSample), load).ok());
      const IntegratorCounters now = plant.counters();
      EXPECT_GT(now.steps, last.steps);
      EXPECT_GT(now.rhs_evals, last.rhs_evals);
      EXPECT_GE(now.rhs_evals, now.steps);
      EXPECT_GT(now.nonlinear_iterations, last.nonlinear_iterations);
      EXPECT_EQ(now.reinits, k);
      last = now;
    }
    if (method == Method::kBdf) {
      EXPECT_GT(last.jacobian_evals, 0);
      EXPECT_GT(last.linear_solver_setups, 0);
    } else {
      EXPECT_EQ(last.jacobian_evals, 0);
    }
    // Two jumps inside (0.005, 0.008), one at its end (not a split) and one
    // before it (ignored): two splits.
    ExternalLoad jumpy = load;
    jumpy.discontinuities = {0.004, 0.006, 0.007, 0.008};
    ASSERT_TRUE(plant.Advance(0.008, u0, jumpy).ok());
    EXPECT_EQ(plant.counters().reinits, 5 + 1 + 2);
    EXPECT_GT(plant.counters().steps, last.steps);
    // A zero-length Advance does nothing.
    ASSERT_TRUE(plant.Advance(0.008, u0, jumpy).ok());
    EXPECT_EQ(plant.counters().reinits, 8);
  }
}

// Each piece costs one χ̇ at its start (CVODE's first derivative) and one per
// nonlinear iteration (fixed point, or Newton with the exact Jacobian); CVODE's
// estimate of the first step (cvHin) adds its own evaluations on top.
long ExtraRhsEvals(const IntegratorCounters& c) {
  return c.rhs_evals - c.nonlinear_iterations - c.reinits;
}

PlantOptions WithInitialStep(Method method, PlantOptions::InitialStep initial_step) {
  PlantOptions options = DefaultOptions(method);
  options.initial_step = initial_step;
  return options;
}

TEST(PlantInitialStep, SmallSkipsCvodesEstimate) {
  EXPECT_EQ(PlantOptions{}.initial_step, PlantOptions::InitialStep::kSmall);
  const PlatformModel model;
  const Vector6d u0 = CalcHoverForces(model, model.home());
  const ExternalLoad load = MovingLoad();
  for (Method method : {Method::kBdf, Method::kAdams}) {
    CvodePlant small(model, WithInitialStep(method, PlantOptions::InitialStep::kSmall),
                     HomeAtRest(model), 0);
    CvodePlant estimated(model, WithInitialStep(method, PlantOptions::InitialStep::kAuto),
                         HomeAtRest(model), 0);
    for (int k = 1; k <= 20; ++k) {
      const Vector6d u = PerturbedInput(u0, k * kSample);
      ASSERT_TRUE(small.Advance(k * kSample, u, load).ok());
      ASSERT_TRUE(estimated.Advance(k * kSample, u, load).ok());
    }
    EXPECT_EQ(ExtraRhsEvals(small.counters()), 0);
    EXPECT_GE(ExtraRhsEvals(estimated.counters()), 20);  // cvHin: ≥ 1 a piece
    EXPECT_EQ(small.counters().error_test_fails, 0);

    // A piece too short for a first step of 1e-7 of it (1e-17 s, under 100
    // ulps of t = 0.02 s) falls back to CVODE's estimate, and still integrates.
    const IntegratorCounters before = small.counters();
    const double t = small.time();
    ASSERT_TRUE(small.Advance(t + 1e-10, u0, load).ok());
    EXPECT_EQ(small.time(), t + 1e-10);
    EXPECT_GT(ExtraRhsEvals(small.counters()), ExtraRhsEvals(before));
  }
}

// The largest one-sample error of the pose against RK4 (h = 5e-6 s) over 300
// samples under PerturbedInput and MovingLoad, each sample re-integrated from
// the plant's own state, at the default tolerances.
double MaxOneSamplePoseError(const PlantOptions& options) {
  constexpr int kRk4StepsPerSample = 200;
  const PlatformModel model;
  const Vector6d u0 = CalcHoverForces(model, model.home());
  const ExternalLoad load = MovingLoad();
  CvodePlant plant(model, options, HomeAtRest(model), 0);
  double worst = 0;
  for (int k = 0; k < 300; ++k) {
    const double t_a = k * kSample, t_b = (k + 1) * kSample;
    const Vector6d u = PerturbedInput(u0, t_a);
    const Vector12d reference = Rk4(model, plant.state(), u, load, t_a, t_b, kRk4StepsPerSample);
    const Status status = plant.Advance(t_b, u, load);
    EXPECT_TRUE(status.ok()) << status.message;
    worst = std::max(worst, (plant.state() - reference).head<6>().cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(PlantInitialStep, SmallIsMoreAccurateThanCvodesEstimate) {
  // Measured max |Δq|, small against auto: BDF 2.8e-10 against 1.6e-9, Adams
  // 4.6e-11 against 5.2e-10 (auto's first steps at order 1 are larger). The
  // bounds are twice small's error, below auto's.
  struct Case {
    Method method;
    double bound;
  };
  for (const Case& c : {Case{Method::kBdf, 6e-10}, Case{Method::kAdams, 1e-10}}) {
    const double small =
        MaxOneSamplePoseError(WithInitialStep(c.method, PlantOptions::InitialStep::kSmall));
    const double estimated =
        MaxOneSamplePoseError(WithInitialStep(c.method, PlantOptions::InitialStep::kAuto));
    EXPECT_LT(small, c.bound) << static_cast<int>(c.method);
    EXPECT_GT(estimated, c.bound) << static_cast<int>(c.method);  // the bound discriminates
  }
}

TEST(PlantReset, RestartsAndMoves) {
  constexpr double kIdenticalTol = 0;  // the same computation from the same state
  const PlatformModel model;
  const Vector6d u0 = CalcHoverForces(model, model.home());
  const ExternalLoad load = MovingLoad();
  CvodePlant fresh(model, PlantOptions{}, HomeAtRest(model), 0.2);
  ASSERT_TRUE(fresh.Advance(0.25, u0, load).ok());

  CvodePlant reused(model, PlantOptions{}, HomeAtRest(model), 0);
  ASSERT_TRUE(reused.Advance(0.1, u0, load).ok());
  reused.Reset(HomeAtRest(model), 0.2);
  EXPECT_EQ(reused.time(), 0.2);
  CvodePlant moved(std::move(reused));
  ASSERT_TRUE(moved.Advance(0.25, u0, load).ok());
  EXPECT_EQ(moved.time(), 0.25);
  EXPECT_TRUE(MatrixNear(moved.state(), fresh.state(), kIdenticalTol));
  EXPECT_EQ(moved.counters().reinits, 2);
}

}  // namespace
}  // namespace stewart
