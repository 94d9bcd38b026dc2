#include "stewart/sim/validity_monitor.h"

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>

#include "stewart/common/number_format.h"
#include "stewart/common/small_cholesky.h"
#include "stewart/model/kinematics.h"

namespace stewart {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

Status CheckChart(const FailureMonitor& monitor, double theta_y, const char* whose, double t) {
  const double distance = AngleChartDistance(theta_y);
  if (!(distance < monitor.angle_chart_margin)) return {};
  return {StopReason::kAngleChart, t,
          std::string(whose) + " θy = " + FormatNumber(theta_y, 6) + " rad is " +
              FormatNumber(distance, 3) + " rad from ±π/2, within monitor.angle_chart_margin = " +
              FormatNumber(monitor.angle_chart_margin, 3) +
              " rad (the X-Y-Z angle chart and E(θ) are singular at ±π/2)"};
}

// σ_min/σ_max of the B whose Gram matrix is `BtB` = BᵀB: σ² are the
// eigenvalues of BᵀB (symmetric, ascending), cheaper than an SVD of B and
// exact enough for ratios far above √ε ≈ 1e-8.
double GramConditioning(const Matrix6d& BtB) {
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(BtB, Eigen::EigenvaluesOnly);
  const Vector6d& lambda = eig.eigenvalues();
  if (eig.info() != Eigen::Success || !(lambda(5) > 0)) return 0.0;
  return std::sqrt(std::max(lambda(0), 0.0) / lambda(5));
}

}  // namespace

double AngleChartDistance(double theta_y) {
  // remainder(θy − π/2, π) ∈ [−π/2, π/2] is θy's offset from the nearest π/2 + kπ.
  return std::fabs(std::remainder(theta_y - kHalfPi, 2 * kHalfPi));
}

double LowestPlatformHeight(const PlatformModel& model, const Vector6d& q, int* which) {
  const Matrix3d R = CalcRotation<double>(q.tail<3>());
  double lowest = q(2);  // the origin
  int index = 0;
  for (int i = 0; i < kLegs; ++i) {
    const double z = q(2) + R.row(2).dot(model.p_PP(i));
    if (z < lowest) {
      lowest = z;
      index = i + 1;
    }
  }
  if (which != nullptr) *which = index;
  return lowest;
}

double InputMatrixConditioning(const PlatformModel& model, const Vector6d& q) {
  const Matrix6d B = CalcInputMatrix(model, q);
  return GramConditioning(B.transpose() * B);
}

// Why a completed Cholesky of H = G − s·I, s = (c² + δ)·t, t = trace G,
// δ = 1e-12, proves that the eigenvalue test below passes (it stands in for
// a 6×6 eigensolver on every sample far from a singularity, at a small
// fraction of its cost). Let 0 ≤ λ₁ ≤ … ≤ λ₆ be the eigenvalues of the
// computed G (both tests use the same G), so t = Σλ ≥ λ₆.
//  1. Exact arithmetic: H positive definite ⇔ λ₁ > s = (c² + δ)·t, and then
//     λ₆ ≤ t − 5λ₁ < t, so λ₁/λ₆ > c² + δ.
//  2. Rounding: the loops' factor is the exact one of H + ΔH with
//     |ΔH| ≤ γ₇·|L||Lᵀ| (Higham, Accuracy and Stability, Thm 10.3), and by
//     Cauchy–Schwarz on the rows of L, ‖|L||Lᵀ|‖₂ ≤ Σᵢ‖Lᵢ‖² = trace(H + ΔH)
//     ≲ t; rounding H's diagonal and s adds ~2ε·t. So a completed
//     factorisation gives λ₁ > s − 10ε·t.
//  3. The eigensolver (backward stable) returns λ̂ within k·ε·‖G‖₂ ≤ k·ε·t
//     of λ, k a modest polynomial in 6: λ̂₁ > (c² + δ − (10 + k)ε)·t and
//     λ̂₆ < (1 + kε)·t, so λ̂₁/λ̂₆ > c² + δ/2 for k up to 1000 (δ = 1e-12 is
//     ~4500 ε), and √ of it rounds to at least c (c < 1: δ/2 is at least
//     1e-12 relative to c², far above the rounding of c², the quotient, √).
// A certificate that fails decides nothing: the eigenvalues do (so the
// decision, the message and its number are the eigenvalue test's). δ costs
// the certificate only the poses whose λ₁/λ₆ is within ~1e-12 of c², and
// the bound λ₆ ≤ t those whose other five σ² are not all small: near the
// threshold (ratio within a factor √(1 + 5c²) of c) the eigenvalues decide.
bool ConditioningCertified(const Matrix6d& BtB, double min_conditioning) {
  constexpr double kMargin = 1e-12;  // δ above
  const double c = min_conditioning;
  const double s = (c * c + kMargin) * BtB.trace();
  Matrix6d H = BtB;
  H.diagonal().array() -= s;
  return IsPositiveDefinite<6>(H);  // false for a NaN in G, and for G = 0
}

Status CheckTrueValidity(const PlatformModel& model, const FailureMonitor& monitor,
                         const Vector6d& q, double t) {
  if (Status s = CheckChart(monitor, q(state::kAngle + 1), "true", t); !s.ok()) return s;
  int which = 0;
  const double lowest = LowestPlatformHeight(model, q, &which);
  if (!(lowest >= monitor.min_joint_height)) {
    const std::string part =
        which == 0 ? "the platform origin" : "platform joint " + std::to_string(which);
    return {StopReason::kBelowBase, t,
            part + " is at z = " + FormatNumber(lowest, 6) +
                " m, below monitor.min_joint_height = " +
                FormatNumber(monitor.min_joint_height, 6) + " m (the base plane is z = 0)"};
  }
  if (monitor.min_conditioning > 0) {  // skip the eigenvalues when off
    const Matrix6d B = CalcInputMatrix(model, q);
    const Matrix6d BtB = B.transpose() * B;
    if (ConditioningCertified(BtB, monitor.min_conditioning)) return {};  // the last check
    const double conditioning = GramConditioning(BtB);
    if (!(conditioning >= monitor.min_conditioning)) {
      return {
          StopReason::kSingular, t,
          "B(q) has σ_min/σ_max = " + FormatNumber(conditioning, 3) +
              ", below monitor.min_conditioning = " + FormatNumber(monitor.min_conditioning, 3) +
              " (near a singular configuration of the legs)"};
    }
  }
  return {};
}

Status CheckEstimateValidity(const FailureMonitor& monitor, const Vector18d& x_hat, double t) {
  return CheckChart(monitor, x_hat(state::kAngle + 1), "estimated", t);
}

void ValidateValidityMonitor(const FailureMonitor& monitor) {
  const double margin = monitor.angle_chart_margin;
  if (!(margin >= 0 && margin < kHalfPi)) {
    throw InvalidParameter("monitor.angle_chart_margin",
                           "must be in [0, π/2) rad (0: off), got " + FormatNumber(margin, 6));
  }
  if (std::isnan(monitor.min_joint_height) ||
      monitor.min_joint_height == std::numeric_limits<double>::infinity()) {
    throw InvalidParameter(
        "monitor.min_joint_height",
        "must be finite or -.inf (off), got " + FormatNumber(monitor.min_joint_height, 6));
  }
  const double c = monitor.min_conditioning;
  if (!(c >= 0 && c < 1)) {
    throw InvalidParameter("monitor.min_conditioning",
                           "must be in [0, 1) (0: off), got " + FormatNumber(c, 6));
  }
}

}  // namespace stewart
