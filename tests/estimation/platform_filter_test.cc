// The platform's EKF model (prediction, transition matrix, measurement), its
// options and factory, and the filter on a platform held still.
#include "stewart/estimation/platform_filter.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "eigen_matrix_compare.h"
#include "finite_difference.h"
#include "model/legs_by_hand.h"
#include "stewart/model/dynamics.h"
#include "stewart/model/kinematics.h"

namespace stewart {
namespace {

using test::CentralDifferenceJacobian;
using test::Compare;
using test::MatrixNear;

constexpr double kDt = 1e-3;  // s, the filter's sample period

// A state the filter meets in a run: near home, moving, loaded. Velocities of
// up to 0.3 m/s and 0.5 rad/s, forces up to 20 N.
Vector18d RandomRealisticState(std::mt19937& gen, const PlatformModel& model) {
  std::uniform_real_distribution<double> u(-1, 1);
  Vector18d x;
  for (int k = 0; k < 18; ++k) x(k) = u(gen);
  x.segment<3>(state::kPosition) = model.home().head<3>() + 0.1 * x.segment<3>(state::kPosition);
  x.segment<3>(state::kAngle) *= 0.2;
  x.segment<3>(state::kVelocity) *= 0.3;
  x.segment<3>(state::kAngularVelocity) *= 0.5;
  x.segment<3>(state::kForce) *= 20;
  x.segment<3>(state::kPoint) *= 0.3;
  return x;
}

// Hover forces plus up to ±5 N per leg: an input the controller produces.
Vector6d RandomInput(std::mt19937& gen, const PlatformModel& model) {
  std::uniform_real_distribution<double> u(-5, 5);
  Vector6d du;
  for (int k = 0; k < 6; ++k) du(k) = u(gen);
  return CalcHoverForces(model, model.home()) + du;
}

// The truth at rest at `pose` with the external force f at r: the leg forces
// u = B(q)⁻¹ [m g e_z − f; −r × f] hold it still, so the filter sees a
// constant pose while being told u.
Vector6d HoldingForces(const PlatformModel& model, const Vector6d& pose, const Vector3d& f,
                       const Vector3d& r) {
  Vector6d wrench;
  wrench.head<3>() = Vector3d(0, 0, model.mass() * model.gravity()) - f;
  wrench.tail<3>() = -r.cross(f);
  return CalcInputMatrix(model, pose).lu().solve(wrench);
}

Vector18d TruthAtRest(const Vector6d& pose, const Vector3d& f, const Vector3d& r) {
  Vector18d x = Vector18d::Zero();
  x.segment<6>(state::kPose) = pose;
  x.segment<3>(state::kForce) = f;
  x.segment<3>(state::kPoint) = r;
  return x;
}

// Central differences of the prediction map with step h = 1e-6: rounding
// eps·|x⁻|/h ≈ 2e-16·20/1e-6 ≈ 4e-9 (|x| ≤ 20 for the force), truncation
// h²·|∂³x⁻/∂x³| ~ 1e-12, negligible.
constexpr double kFdStep = 1e-6;

Matrix18d FiniteDifferencePhi(const PlatformFilterModel& fm, const Vector18d& x, const Vector6d& u,
                              double dt) {
  return CentralDifferenceJacobian(
      [&](const Vector18d& xk) { return fm.Predict(xk, u, dt, nullptr); }, x, kFdStep);
}

// Largest |a − b| / max(1, |b|) entry.
double WorstRelative(const Matrix18d& a, const Matrix18d& b) {
  return ((a - b).array() / b.cwiseAbs().cwiseMax(1.0).array()).abs().maxCoeff();
}

// Φ against ∂x⁻/∂x where the trajectory is an equilibrium (ẋ = 0: at rest,
// legs balancing gravity and an external force, pose off home). A is then
// constant along the step, the exact Jacobian of the flow is exp(AΔt) and
// that of one RK4 step its 4th-order Taylor polynomial, so Φ differs from it
// only by (AΔt)⁴/24 (measured worst 3e-10, FD rounding included). The
// tolerance sits below the third-order term (AΔt)³/6 (a Φ truncated after
// the square is off by 3e-8 here) and far below the second-order ½(AΔt)²
// (≈ 1e-5), so each term of the series is checked.
constexpr double kPhiAtEquilibriumTol = 1e-8;

// Away from equilibrium A varies along the step and freezing it at the start
// costs Φ_exact − Φ = ½Δt²Ȧ + O(Δt³), up to ~1.5e-5 for these states (Ȧ
// from ω up to 0.5 rad/s and 20 N loads): the EKF's usual approximation, not
// a defect. Adding that known term, estimated as ½Δt²(A(x⁻) − A(x))/Δt,
// leaves the third-order terms, of order ½Δt³|A||Ȧ| ≈ 5e-10·70·30 ≈ 1e-6
// at worst (|A| ≤ 70 from ∂ω̇/∂r = I'⁻¹[f]× with 20 N; measured worst
// 2.6e-7), so 1e-6 relative; a Φ missing its second-order term is off by
// 3.6e-5 here.
constexpr double kPhiMovingTol = 1e-6;
// The uncorrected gap must be visible, or the correction test says nothing.
constexpr double kMinFrozenAGap = 1e-6;

TEST(PlatformFilterModel, PhiEqualsJacobianOfPredictionAtEquilibrium) {
  const PlatformModel model;
  const PlatformFilterModel fm(model);
  Vector6d pose = model.home();
  pose += (Vector6d() << 0.03, -0.02, 0.05, 0.04, -0.03, 0.1).finished();
  const Vector3d f(4.0, -3.0, -8.0), r(0.15, -0.1, 0.05);
  const Vector18d x = TruthAtRest(pose, f, r);
  const Vector6d u = HoldingForces(model, pose, f, r);
  Matrix18d Phi;
  const Vector18d x_pred = fm.Predict(x, u, kDt, &Phi);
  // An equilibrium to rounding (the hold solve leaves ~1e-15 m/s²).
  ASSERT_TRUE(MatrixNear(x_pred, x, 1e-14, Compare::kRelative));
  const Matrix18d Phi_fd = FiniteDifferencePhi(fm, x, u, kDt);
  EXPECT_TRUE(MatrixNear(Phi, Phi_fd, kPhiAtEquilibriumTol, Compare::kRelative));
}

TEST(PlatformFilterModel, PhiMatchesJacobianOfPredictionUpToFrozenATerm) {
  const PlatformModel model;
  const PlatformFilterModel fm(model);
  std::mt19937 gen(21);
  double worst_gap = 0;
  for (int n = 0; n < 20; ++n) {
    const Vector18d x = RandomRealisticState(gen, model);
    const Vector6d u = RandomInput(gen, model);
    Matrix18d Phi;
    const Vector18d x_pred = fm.Predict(x, u, kDt, &Phi);
    const Matrix18d Phi_fd = FiniteDifferencePhi(fm, x, u, kDt);
    const Matrix18d A_dot =
        (CalcClosedFormJ_xdot_x(model, x_pred, u) - CalcClosedFormJ_xdot_x(model, x, u)) / kDt;
    const Matrix18d Phi_corrected = Phi + 0.5 * kDt * kDt * A_dot;
    EXPECT_TRUE(MatrixNear(Phi_corrected, Phi_fd, kPhiMovingTol, Compare::kRelative));
    worst_gap = std::max(worst_gap, WorstRelative(Phi, Phi_fd));
    // f and r are constants of the model: their rows of Φ are exactly [0 I].
    Mat<double, 6, 18> constant_rows = Mat<double, 6, 18>::Zero();
    constant_rows.rightCols<6>().setIdentity();
    EXPECT_TRUE(MatrixNear(Phi.bottomRows<6>(), constant_rows, 0.0));
  }
  EXPECT_GT(worst_gap, kMinFrozenAGap);
}

TEST(PlatformFilterModel, PhiConvergesToExactJacobianAsStepShrinks) {
  // Freezing A costs O(Δt²): halving Δt must quarter |Φ − ∂x⁻/∂x|. Checked at
  // Δt = 8 ms and 4 ms, where the error (9e-4, 2e-4) stands far above the FD
  // rounding (~1e-9). Ratio 4 expected; [3, 5] allows the O(Δt³) term.
  constexpr double kMinRatio = 3.0, kMaxRatio = 5.0;
  const PlatformModel model;
  const PlatformFilterModel fm(model);
  std::mt19937 gen(22);
  const Vector18d x = RandomRealisticState(gen, model);
  const Vector6d u = RandomInput(gen, model);
  auto error_at = [&](double dt) {
    Matrix18d Phi;
    fm.Predict(x, u, dt, &Phi);
    return (Phi - FiniteDifferencePhi(fm, x, u, dt)).cwiseAbs().maxCoeff();
  };
  const double ratio = error_at(8e-3) / error_at(4e-3);
  EXPECT_GT(ratio, kMinRatio);
  EXPECT_LT(ratio, kMaxRatio);
}

// One RK4 step of 1 ms against 100 substeps of 10 µs (itself exact to
// ~1e-21). RK4's local error is Δt⁵/120·|x⁽⁵⁾| ≈ 8e-18·|x⁽⁵⁾|, with |x⁽⁵⁾|
// up to ~3e4 for these loaded, spinning states (measured worst 2.5e-13,
// relative to max(1, |x|)). 2e-12 leaves a margin of 8 and still catches a
// second-order scheme, whose error Δt³/6·|x⁽³⁾| is ~1e-8.
constexpr double kRk4Tol = 2e-12;
constexpr int kFineSubsteps = 100;

TEST(PlatformFilterModel, Rk4PredictionMatchesFineIntegration) {
  const PlatformModel model;
  const PlatformFilterModel coarse(model, 1);
  const PlatformFilterModel fine(model, kFineSubsteps);
  EXPECT_EQ(fine.prediction_substeps(), kFineSubsteps);
  std::mt19937 gen(23);
  for (int n = 0; n < 20; ++n) {
    const Vector18d x = RandomRealisticState(gen, model);
    const Vector6d u = RandomInput(gen, model);
    const Vector18d x_coarse = coarse.Predict(x, u, kDt, nullptr);
    const Vector18d x_fine = fine.Predict(x, u, kDt, nullptr);
    EXPECT_TRUE(MatrixNear(x_coarse, x_fine, kRk4Tol, Compare::kRelative));
    // The prediction must actually move the state (a zero step would pass).
    EXPECT_GT((x_fine - x).norm(), 1e-5);
  }
}

TEST(PlatformFilterModel, Rk4LocalErrorIsFifthOrder) {
  // Local error ∝ Δt⁵: halving Δt divides it by 32. At Δt = 40 ms and 20 ms
  // the errors (~1e-8 … 1e-10) stand well above rounding; [20, 45] allows
  // the next-order term.
  constexpr double kMinRatio = 20.0, kMaxRatio = 45.0;
  const PlatformModel model;
  const PlatformFilterModel coarse(model, 1);
  const PlatformFilterModel fine(model, 400);
  std::mt19937 gen(24);
  const Vector18d x = RandomRealisticState(gen, model);
  const Vector6d u = RandomInput(gen, model);
  auto error_at = [&](double dt) {
    return (coarse.Predict(x, u, dt, nullptr) - fine.Predict(x, u, dt, nullptr)).norm();
  };
  const double ratio = error_at(0.04) / error_at(0.02);
  EXPECT_GT(ratio, kMinRatio);
  EXPECT_LT(ratio, kMaxRatio);
}

// Free flight: no leg forces, the external force through the centre of mass
// (r = 0), no rotation (ω = 0). The platform then moves with the constant
// acceleration a = f/m − g e_z at a fixed attitude, so over Δt, by hand,
//   t⁻ = t + v Δt + ½ a Δt²,   v⁻ = v + a Δt,   θ⁻ = θ,   ω⁻ = 0,
// which RK4 integrates exactly (a quadratic in time), and A = ∂ẋ/∂x is
// constant along the step and nilpotent (A³ = 0), so Φ = I + AΔt + ½(AΔt)²
// exactly: besides I, Φ_tv = Δt I, Φ_vf = Δt/m I, Φ_tf = Δt²/(2m) I,
// Φ_θω = Δt E⁻¹, Φ_ωr = −Δt I'⁻¹[f]×, Φ_θr = −½Δt² E⁻¹ I'⁻¹[f]×, with E and
// I' = R I Rᵀ computed here from AngleAxis. Rounding only: measured worst
// 2e-17 relative to max(1, |entry|); 1e-14 leaves a margin of 500, and a
// missing second-order term of Φ (Φ_tf ≈ 3e-7, Φ_θr up to ~4e-5) is caught.
constexpr double kFreeFlightTol = 1e-14;

Matrix3d Skew(const Vector3d& a) {
  Matrix3d a_cross;
  a_cross << 0, -a(2), a(1), a(2), 0, -a(0), -a(1), a(0), 0;
  return a_cross;
}

TEST(PlatformFilterModel, PredictionAndPhiOfFreeFlightAreThoseComputedByHand) {
  const PlatformModel model;
  const PlatformFilterModel fm(model);
  std::mt19937 gen(26);
  for (int n = 0; n < 5; ++n) {
    Vector18d x = RandomRealisticState(gen, model);
    x.segment<3>(state::kAngularVelocity).setZero();
    x.segment<3>(state::kPoint).setZero();
    const Vector3d theta = x.segment<3>(state::kAngle), v = x.segment<3>(state::kVelocity);
    const Vector3d f = x.segment<3>(state::kForce);
    const double m = model.mass();
    const Vector3d a = f / m - model.gravity() * Vector3d::UnitZ();
    Vector18d x_expected = x;
    x_expected.segment<3>(state::kPosition) += v * kDt + 0.5 * a * kDt * kDt;
    x_expected.segment<3>(state::kVelocity) += a * kDt;

    const Matrix3d I3 = Matrix3d::Identity();
    const Matrix3d R = test::RotationByAngleAxis(theta);
    const Matrix3d E_inv = test::AngularVelocityMapByAngleAxis(theta).inverse();
    const Matrix3d dwdot_dr = -R * model.I_P_inv() * R.transpose() * Skew(f);
    Matrix18d Phi_expected = Matrix18d::Identity();
    Phi_expected.block<3, 3>(state::kPosition, state::kVelocity) = kDt * I3;
    Phi_expected.block<3, 3>(state::kVelocity, state::kForce) = kDt / m * I3;
    Phi_expected.block<3, 3>(state::kPosition, state::kForce) = kDt * kDt / (2 * m) * I3;
    Phi_expected.block<3, 3>(state::kAngle, state::kAngularVelocity) = kDt * E_inv;
    Phi_expected.block<3, 3>(state::kAngularVelocity, state::kPoint) = kDt * dwdot_dr;
    Phi_expected.block<3, 3>(state::kAngle, state::kPoint) = 0.5 * kDt * kDt * E_inv * dwdot_dr;

    const Vector6d no_legs = Vector6d::Zero();
    Matrix18d Phi;
    EXPECT_TRUE(MatrixNear(fm.Predict(x, no_legs, kDt, &Phi), x_expected, kFreeFlightTol,
                           Compare::kRelative));
    EXPECT_TRUE(MatrixNear(fm.Predict(x, no_legs, kDt, nullptr), x_expected, kFreeFlightTol,
                           Compare::kRelative));
    EXPECT_TRUE(MatrixNear(Phi, Phi_expected, kFreeFlightTol, Compare::kRelative));
  }
}

// Measure = [leg lengths; r] computed here from the joint positions, with H
// against central differences of Measure itself; an unmeasured point axis
// has h = 0 and a zero row of H.
TEST(PlatformFilterModel, MeasureIsLegLengthsAndPointWithFiniteDifferenceJacobian) {
  const PlatformModel model;
  std::mt19937 gen(25);
  for (const std::array<bool, 3> axes :
       {std::array<bool, 3>{true, true, true}, std::array<bool, 3>{true, false, true}}) {
    const PlatformFilterModel fm(model, 1, axes);
    const Vector18d x = RandomRealisticState(gen, model);
    Vector9d y_expected;
    y_expected << test::LegLengthsByHand(model, x.head<6>()), x.segment<3>(state::kPoint);
    for (int a = 0; a < 3; ++a) {
      if (!axes[a]) y_expected(measurement::kPoint + a) = 0;
    }
    Matrix9x18d H;
    // Lengths ~1 m from the same sums in another order: a few ulps.
    EXPECT_TRUE(MatrixNear(fm.Measure(x, &H), y_expected, 1e-15, Compare::kRelative));
    const Matrix9x18d H_fd = CentralDifferenceJacobian(
        [&](const Vector18d& xk) { return fm.Measure(xk, nullptr); }, x, kFdStep);
    // The FD rounding of lengths ~1 m: eps/h ≈ 2e-10, far below 1e-6.
    EXPECT_TRUE(MatrixNear(H, H_fd, 1e-6, Compare::kRelative));
    for (int a = 0; a < 3; ++a) {
      if (!axes[a]) {
        EXPECT_TRUE(MatrixNear(H.row(measurement::kPoint + a), Vector18d::Zero().transpose(), 0.0));
      }
    }
  }
}

TEST(PlatformFilterModel, RejectsBadStepAndSubsteps) {
  const PlatformModel model;
  EXPECT_THROW(PlatformFilterModel(model, 0), InvalidParameter);
  const PlatformFilterModel fm(model);
  Vector18d x = Vector18d::Zero();
  x.head<6>() = model.home();
  const Vector6d u = CalcHoverForces(model, model.home());
  EXPECT_THROW(fm.Predict(x, u, 0.0, nullptr), std::invalid_argument);
  EXPECT_THROW(fm.Predict(x, u, -kDt, nullptr), std::invalid_argument);
  EXPECT_THROW(fm.Predict(x, u, std::numeric_limits<double>::quiet_NaN(), nullptr),
               std::invalid_argument);
}

TEST(PlatformFilter, StaysAtHomeAtRestWithExactMeasurements) {
  // Hover forces, no external force, exact measurements: the initial estimate
  // is the truth, so any motion of the estimate is drift. Rounding: the
  // residual acceleration of the hover solve is ~1e-15 m/s², which over 1 s
  // moves t by ~1e-15 m even unobserved; the updates pull the estimate back
  // every step. Measured worst: pose 4e-16, twist 3e-15, force 2e-14, point
  // 0; the bounds leave ~30× for other compilers' rounding. A dynamics error
  // of one step's ½gΔt² ≈ 5e-6 m would be caught many times over.
  constexpr int kSteps = 1000;
  constexpr double kPoseTol = 1e-14;      // m, rad (|t| ~ 1: ~50 ulps)
  constexpr double kVelocityTol = 1e-13;  // m/s, rad/s
  constexpr double kForceTol = 1e-12;     // N
  constexpr double kPointTol = 1e-15;     // m
  const PlatformModel model;
  const Vector3d r(0.1, -0.05, 0.02);
  const Vector18d truth = TruthAtRest(model.home(), Vector3d::Zero(), r);
  const Vector9d y = CalcMeasurement(model, truth);
  PlatformEkf ekf = MakePlatformEkf(model, {}, {}, y);
  const Vector6d u = CalcHoverForces(model, model.home());
  for (int k = 0; k < kSteps; ++k) {
    if (k > 0) {
      ASSERT_TRUE(ekf.Predict(u, kDt));
    }
    const auto result = ekf.Update(y);
    ASSERT_TRUE(result.status.ok()) << "step " << k;
    EXPECT_TRUE(
        MatrixNear(ekf.state().segment<6>(state::kPose), truth.segment<6>(state::kPose), kPoseTol))
        << "step " << k;
  }
  const Vector18d& x = ekf.state();
  EXPECT_TRUE(MatrixNear(x.segment<6>(state::kTwist), Vector6d::Zero(), kVelocityTol));
  EXPECT_TRUE(MatrixNear(x.segment<3>(state::kForce), Vector3d::Zero(), kForceTol));
  EXPECT_TRUE(MatrixNear(x.segment<3>(state::kPoint), r, kPointTol));
  // After 1 s of exact data the filter must be confident in the pose: the
  // position std falls well below the 1e-5 m leg noise it assumes.
  EXPECT_LT(std::sqrt(ekf.covariance()(state::kPosition, state::kPosition)), 1e-5);
}

TEST(PlatformFilter, EstimatesConstantExternalForceFromNoisyMeasurements) {
  // The truth is held still at home by legs that balance a constant force f
  // at r; the filter starts with f̂ = 0 and must find f from the difference
  // between the commanded u and the platform's failure to accelerate.
  // Default sensor noise, fixed seed. Checked after 2 s: every component of
  // f̂ − f within 4 of the filter's own σ (a consistency check that fails for
  // a biased or overconfident filter), and σ_f itself below 2e-3 N (500×
  // below the initial 1 N; measured 8.4e-4 N) so that the check is not vacuous.
  constexpr int kSteps = 2000;
  constexpr double kSigmas = 4.0;
  constexpr double kMaxForceStd = 2e-3;  // N
  const PlatformModel model;
  const Vector3d f(3.0, -2.0, -5.0), r(0.1, 0.05, 0.03);
  const Vector18d truth = TruthAtRest(model.home(), f, r);
  const Vector6d u = HoldingForces(model, model.home(), f, r);
  // The truth really is at rest under u.
  ASSERT_TRUE(MatrixNear(CalcAugmentedStateDerivative(model, truth, u), Vector18d::Zero(), 1e-12));
  const SensorOptions sensors;
  std::mt19937 gen(31);
  std::normal_distribution<double> n(0, 1);
  auto measure = [&]() {
    Vector9d y = CalcMeasurement(model, truth);
    for (int i = 0; i < kLegs; ++i)
      y(measurement::kLegLengths + i) += sensors.leg_length_std * n(gen);
    for (int i = 0; i < 3; ++i) y(measurement::kPoint + i) += sensors.point_std * n(gen);
    return y;
  };
  Vector9d y = measure();
  PlatformEkf ekf = MakePlatformEkf(model, {}, sensors, y);
  for (int k = 0; k < kSteps; ++k) {
    if (k > 0) {
      y = measure();
      ASSERT_TRUE(ekf.Predict(u, kDt));
    }
    ASSERT_TRUE(ekf.Update(y).status.ok()) << "step " << k;
  }
  const Vector3d f_err = ekf.state().segment<3>(state::kForce) - f;
  for (int i = 0; i < 3; ++i) {
    const double sigma = std::sqrt(ekf.covariance()(state::kForce + i, state::kForce + i));
    EXPECT_LT(std::abs(f_err(i)), kSigmas * sigma) << "force component " << i;
    EXPECT_LT(sigma, kMaxForceStd) << "force component " << i;
  }
}

// Every NoiseStd group by name, for the Validate tests.
struct GroupField {
  const char* name;
  double NoiseStd::*member;
};
constexpr GroupField kGroupFields[] = {
    {"position", &NoiseStd::position}, {"angle", &NoiseStd::angle},
    {"velocity", &NoiseStd::velocity}, {"angular_velocity", &NoiseStd::angular_velocity},
    {"force", &NoiseStd::force},       {"point", &NoiseStd::point},
};

// Runs `fn` and returns the field of the InvalidParameter it throws, or
// "<none>" if it throws nothing.
template <class Fn>
std::string ThrownField(Fn fn) {
  try {
    fn();
  } catch (const InvalidParameter& e) {
    return e.field();
  }
  return "<none>";
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(PlatformFilterOptions, EstimatorValidateNamesTheField) {
  EXPECT_NO_THROW(EstimatorOptions{}.Validate());
  for (const GroupField& g : kGroupFields) {
    for (const double bad : {-1.0, kNaN, kInf}) {
      EstimatorOptions o;
      o.process_std.*g.member = bad;
      EXPECT_EQ(ThrownField([&] { o.Validate(); }), std::string("estimator.process_std.") + g.name)
          << bad;
    }
    EstimatorOptions zero_process;
    zero_process.process_std.*g.member = 0.0;  // a perfectly known group is allowed
    EXPECT_NO_THROW(zero_process.Validate()) << g.name;

    for (const double bad : {0.0, kNaN, kInf, -kInf}) {
      EstimatorOptions o;
      o.initial_std.*g.member = bad;
      EXPECT_EQ(ThrownField([&] { o.Validate(); }), std::string("estimator.initial_std.") + g.name)
          << bad;
    }
    EstimatorOptions negative_initial;
    negative_initial.initial_std.*g.member = -1.0;
    if (g.member == &NoiseStd::point) {
      EXPECT_NO_THROW(negative_initial.Validate());  // the sentinel
    } else {
      EXPECT_EQ(ThrownField([&] { negative_initial.Validate(); }),
                std::string("estimator.initial_std.") + g.name);
    }
  }
  EstimatorOptions o;
  o.prediction_substeps = 0;
  EXPECT_EQ(ThrownField([&] { o.Validate(); }), "estimator.prediction_substeps");
}

TEST(PlatformFilterOptions, SensorValidateNamesTheField) {
  EXPECT_NO_THROW(SensorOptions{}.Validate());
  EXPECT_NO_THROW((SensorOptions{0.0, 0.0}.Validate()));  // a noiseless truth
  for (const double bad : {-1e-6, kNaN, kInf}) {
    SensorOptions legs;
    legs.leg_length_std = bad;
    EXPECT_EQ(ThrownField([&] { legs.Validate(); }), "sensors.leg_length_std") << bad;
    SensorOptions point;
    point.point_std = bad;
    EXPECT_EQ(ThrownField([&] { point.Validate(); }), "sensors.point_std") << bad;
  }
}

TEST(PlatformFilterFactory, InitialEstimateAndCovariancesAreAsTabulated) {
  const PlatformModel model;
  std::mt19937 gen(41);
  const Vector18d truth = RandomRealisticState(gen, model);
  const Vector9d y0 = CalcMeasurement(model, truth);
  const SensorOptions sensors{2e-5, 3e-3};
  const PlatformEkf ekf = MakePlatformEkf(model, {}, sensors, y0);

  Vector18d x0_expected = Vector18d::Zero();
  x0_expected.head<6>() = model.home();
  x0_expected.segment<3>(state::kPoint) = y0.tail<3>();
  EXPECT_TRUE(MatrixNear(ekf.state(), x0_expected, 0.0));

  // Variances, exactly σ² per group as tabulated (the sentinel gives σ_r).
  const auto group_diag = [](double a, double b, double c, double d, double e, double f) {
    Vector18d v;
    v << a, a, a, b, b, b, c, c, c, d, d, d, e, e, e, f, f, f;
    return Matrix18d(v.cwiseAbs2().asDiagonal());
  };
  EXPECT_TRUE(MatrixNear(ekf.covariance(), group_diag(1e-4, 1e-4, 1e-3, 1e-3, 1.0, 3e-3), 0.0));
  EXPECT_TRUE(MatrixNear(ekf.process_noise(), group_diag(1e-7, 1e-7, 1e-6, 1e-6, 7e-5, 1e-2), 0.0));
  Vector9d r_diag;
  r_diag << 2e-5, 2e-5, 2e-5, 2e-5, 2e-5, 2e-5, 3e-3, 3e-3, 3e-3;
  EXPECT_TRUE(MatrixNear(ekf.measurement_noise(), Matrix9d(r_diag.cwiseAbs2().asDiagonal()), 0.0));
  EXPECT_EQ(ekf.model().prediction_substeps(), 1);

  // An explicit initial point std replaces the sentinel.
  EstimatorOptions explicit_point;
  explicit_point.initial_std.point = 0.05;
  explicit_point.prediction_substeps = 3;
  const PlatformEkf ekf2 = MakePlatformEkf(model, explicit_point, sensors, y0);
  EXPECT_EQ(ekf2.covariance()(state::kPoint, state::kPoint), 0.05 * 0.05);
  EXPECT_EQ(ekf2.model().prediction_substeps(), 3);
}

TEST(PlatformFilterFactory, NoiselessSensorsAreFlooredInR) {
  const PlatformModel model;
  const Vector9d y0 =
      CalcMeasurement(model, TruthAtRest(model.home(), Vector3d::Zero(), Vector3d::Zero()));
  const PlatformEkf ekf = MakePlatformEkf(model, {}, SensorOptions{0.0, 0.0}, y0);
  const double floor_variance = kMinFilterSensorStd * kMinFilterSensorStd;
  EXPECT_TRUE(MatrixNear(ekf.measurement_noise(), floor_variance * Matrix9d::Identity(), 0.0));
  EXPECT_EQ(ekf.covariance()(state::kPoint, state::kPoint), floor_variance);
}

TEST(PlatformFilterFactory, RejectsBadInput) {
  const PlatformModel model;
  Vector9d y0 =
      CalcMeasurement(model, TruthAtRest(model.home(), Vector3d::Zero(), Vector3d::Zero()));
  EstimatorOptions bad_estimator;
  bad_estimator.process_std.force = -1;
  EXPECT_EQ(ThrownField([&] { MakePlatformEkf(model, bad_estimator, {}, y0); }),
            "estimator.process_std.force");
  EXPECT_EQ(ThrownField([&] {
              MakePlatformEkf(model, {}, SensorOptions{-1, 1e-3}, y0);
            }),
            "sensors.leg_length_std");
  y0(3) = kNaN;
  EXPECT_EQ(ThrownField([&] { MakePlatformEkf(model, {}, {}, y0); }), "first_measurement");
}

}  // namespace
}  // namespace stewart
