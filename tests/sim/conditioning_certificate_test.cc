// The Cholesky certificate of the "singular" check (sim/validity_monitor.cc,
// ConditioningCertified): it may only ever say "passes" where σ_min/σ_max of
// B(q) is at least the threshold, and with it CheckTrueValidity decides as
// the eigenvalue test alone, InputMatrixConditioning(q) ≥ c, on every pose.
// The reference is an SVD of B (independent of BᵀB and its eigenvalues).
#include "stewart/sim/validity_monitor.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/SVD>

#include "stewart/model/kinematics.h"
#include "stewart/sim/scenario.h"

namespace stewart {
namespace {

Vector6d Pose(double x, double y, double z, double tx, double ty, double tz) {
  Vector6d q;
  q << x, y, z, tx, ty, tz;
  return q;
}

Matrix6d Gram(const PlatformModel& model, const Vector6d& q) {
  const Matrix6d B = CalcInputMatrix(model, q);
  return B.transpose() * B;
}

double SvdConditioning(const PlatformModel& model, const Vector6d& q) {
  const Eigen::JacobiSVD<Matrix6d> svd(CalcInputMatrix(model, q));
  return svd.singularValues()(5) / svd.singularValues()(0);
}

// Only the "singular" check: the chart and the base plane off.
FailureMonitor OnlySingular(double min_conditioning) {
  FailureMonitor m;
  m.angle_chart_margin = 0;
  m.min_joint_height = -std::numeric_limits<double>::infinity();
  m.min_conditioning = min_conditioning;
  return m;
}

// θz (rad, the other coordinates at home) where `ratio`(q) = `target`, by
// bisection on [0, 1.55]: σ_min/σ_max and σ_min²/Σσ² fall from home to the
// twist singularity near 90° (validity_monitor_test.cc). The ratio at the
// returned θz is just above target.
template <typename Ratio>
double TwistWhere(Ratio ratio, double target) {
  double lo = 0, hi = 1.55;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ratio(Pose(0, 0, 1.0, 0, 0, mid)) > target ? lo : hi) = mid;
  }
  return lo;
}

double TwistAtConditioning(const PlatformModel& model, double target) {
  return TwistWhere([&](const Vector6d& q) { return InputMatrixConditioning(model, q); }, target);
}

// σ_min² / Σσ² from the SVD: the certificate holds where it exceeds c² + δ.
double SmallestShare(const PlatformModel& model, const Vector6d& q) {
  const Eigen::JacobiSVD<Matrix6d> svd(CalcInputMatrix(model, q));
  const Vector6d sigma = svd.singularValues();
  return sigma(5) * sigma(5) / sigma.squaredNorm();
}

TEST(ConditioningCertificate, HomeIsCertifiedAndItsRatioIsAboveTheThreshold) {
  const PlatformModel model;
  const double c = FailureMonitor{}.min_conditioning;
  const Vector6d home = Pose(0, 0, 1.0, 0, 0, 0);
  EXPECT_TRUE(ConditioningCertified(Gram(model, home), c));
  EXPECT_GE(SvdConditioning(model, home), c);
  EXPECT_TRUE(CheckTrueValidity(model, OnlySingular(c), home, 0).ok());
  // Nothing is certified above the largest possible ratio: c² t ≥ λ₁ for
  // c ≥ 1/√6 (t ≥ 6 λ₁).
  EXPECT_FALSE(ConditioningCertified(Gram(model, home), 0.5));
}

TEST(ConditioningCertificate, NearTheThresholdTheEigenvaluesDecide) {
  const PlatformModel model;
  const double c = FailureMonitor{}.min_conditioning;
  const double tz = TwistAtConditioning(model, c);
  // Just above c (bisection to the last bits of θz: the ratio is within
  // ~1e-12 of c), the certificate cannot hold (λ₁ ≈ c² λ₆ < c² t) but the
  // eigenvalue test passes; just past it, the check fails with its number.
  const Vector6d above = Pose(0, 0, 1.0, 0, 0, tz);
  ASSERT_GE(InputMatrixConditioning(model, above), c);
  EXPECT_NEAR(SvdConditioning(model, above), c, 1e-9);  // the bisection found c
  EXPECT_FALSE(ConditioningCertified(Gram(model, above), c));
  EXPECT_TRUE(CheckTrueValidity(model, OnlySingular(c), above, 0).ok());

  const Vector6d past = Pose(0, 0, 1.0, 0, 0, tz + 1e-6);
  ASSERT_LT(InputMatrixConditioning(model, past), c);
  EXPECT_FALSE(ConditioningCertified(Gram(model, past), c));
  const Status s = CheckTrueValidity(model, OnlySingular(c), past, 0.5);
  EXPECT_EQ(s.reason, StopReason::kSingular);
  EXPECT_EQ(s.message,
            "B(q) has σ_min/σ_max = 0.01, below monitor.min_conditioning = 0.01 "
            "(near a singular configuration of the legs)");
  // The certificate's own edge, σ_min² = (c² + δ)·Σσ² (δ = 1e-12), lies
  // between: a per cent of σ_min²/Σσ² either side of it decides.
  const auto share = [&](const Vector6d& q) { return SmallestShare(model, q); };
  const double edge = c * c + 1e-12;
  const double tz_in = TwistWhere(share, 1.01 * edge);
  const double tz_out = TwistWhere(share, 0.99 * edge);
  EXPECT_TRUE(ConditioningCertified(Gram(model, Pose(0, 0, 1.0, 0, 0, tz_in)), c));
  EXPECT_FALSE(ConditioningCertified(Gram(model, Pose(0, 0, 1.0, 0, 0, tz_out)), c));
  EXPECT_TRUE(CheckTrueValidity(model, OnlySingular(c), Pose(0, 0, 1.0, 0, 0, tz_out), 0).ok());
  EXPECT_LT(tz_in, tz_out);
  EXPECT_LT(tz_out, tz);  // the eigenvalues still pass it: σ_min/σ_max > c there
}

TEST(ConditioningCertificate, DecidesAsTheEigenvaluesOnRandomPoses) {
  // Poses over the workspace and poses crowded near the twist singularity
  // (θz near ±90°, where the ratio crosses every threshold below), for
  // several thresholds: the check's decision is the eigenvalue test's, and a
  // certified pose has an SVD ratio ≥ c.
  const PlatformModel model;
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-1, 1);
  int certified = 0, decided_by_eigenvalues = 0, failed = 0;
  for (int k = 0; k < 20000; ++k) {
    const bool near_singular = k % 2 == 1;
    const double tz =
        near_singular ? std::copysign(1.50 + 0.09 * std::fabs(u(rng)), u(rng)) : 1.6 * u(rng);
    const Vector6d q =
        Pose(0.2 * u(rng), 0.2 * u(rng), 1.0 + 0.3 * u(rng), 0.4 * u(rng), 0.4 * u(rng), tz);
    const double c = k % 5 == 0 ? 0.1 : (k % 5 == 1 ? 0.3 : 0.01);
    const Matrix6d G = Gram(model, q);
    const bool expected = InputMatrixConditioning(model, q) >= c;
    const Status s = CheckTrueValidity(model, OnlySingular(c), q, 0);
    ASSERT_EQ(s.ok(), expected) << q.transpose() << " c " << c << ": " << s.message;
    if (ConditioningCertified(G, c)) {
      ++certified;
      // The SVD's ratio: ≥ c up to its own rounding (relative ~1e-15 / ratio).
      ASSERT_GE(SvdConditioning(model, q), c * (1 - 1e-12)) << q.transpose() << " c " << c;
    } else if (expected) {
      ++decided_by_eigenvalues;
    } else {
      ++failed;
    }
  }
  // Both branches and both outcomes occurred (the counts of this seed).
  EXPECT_GT(certified, 1000);
  EXPECT_GT(decided_by_eigenvalues, 100);
  EXPECT_GT(failed, 100);
}

TEST(ConditioningCertificate, NothingIsCertifiedForASingularOrNonFiniteB) {
  const double c = FailureMonitor{}.min_conditioning;
  EXPECT_FALSE(ConditioningCertified(Matrix6d::Zero(), c));
  Matrix6d rank5 = Matrix6d::Identity();
  rank5(3, 3) = 0;
  EXPECT_FALSE(ConditioningCertified(rank5, c));
  Matrix6d nan = Matrix6d::Identity();
  nan(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ConditioningCertified(nan, c));
  // σ² = 1 … 1, c² + δ below 1/6: certified. σ² = λ, 1, …, 1: H = G − s·I
  // is singular at λ = s = (c² + δ)(5 + λ), λ = 5(c² + δ)/(1 − c² − δ); a
  // tenth of a per cent either side decides.
  EXPECT_TRUE(ConditioningCertified(Matrix6d::Identity(), c));
  const double edge = 5 * (c * c + 1e-12) / (1 - c * c - 1e-12);
  Matrix6d G = Matrix6d::Identity();
  G(0, 0) = 0.999 * edge;
  EXPECT_FALSE(ConditioningCertified(G, c));
  G(0, 0) = 1.001 * edge;
  EXPECT_TRUE(ConditioningCertified(G, c));
}

}  // namespace
}  // namespace stewart
