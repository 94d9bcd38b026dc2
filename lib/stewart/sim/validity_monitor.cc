#include "stewart/sim/validity_monitor.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>

#include "stewart/model/kinematics.h"

namespace stewart {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

std::string Printf(const char* fmt, ...) {
  char buf[320];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

RunStatus CheckChart(const FailureMonitor& monitor, double theta_y, const char* whose, double t) {
  const double distance = AngleChartDistance(theta_y);
  if (!(distance < monitor.angle_chart_margin)) return {};
  return {false, t, "angle-chart",
          Printf("%s θy = %.6g rad is %.3g rad from ±π/2, within monitor.angle_chart_margin = "
                 "%.3g rad (the X-Y-Z angle chart and E(θ) are singular at ±π/2)",
                 whose, theta_y, distance, monitor.angle_chart_margin)};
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
  // σ² are the eigenvalues of BᵀB (symmetric, ascending): cheaper than an
  // SVD each sample, and exact enough for ratios far above √ε ≈ 1e-8.
  const Matrix6d B = CalcInputMatrix(model, q);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(B.transpose() * B, Eigen::EigenvaluesOnly);
  const Vector6d& lambda = eig.eigenvalues();
  if (eig.info() != Eigen::Success || !(lambda(5) > 0)) return 0.0;
  return std::sqrt(std::max(lambda(0), 0.0) / lambda(5));
}

RunStatus CheckTrueValidity(const PlatformModel& model, const FailureMonitor& monitor,
                            const Vector6d& q, double t) {
  if (RunStatus s = CheckChart(monitor, q(state::kAngle + 1), "true", t); !s.ok) return s;
  int which = 0;
  const double lowest = LowestPlatformHeight(model, q, &which);
  if (!(lowest >= monitor.min_joint_height)) {
    const std::string part = which == 0 ? "the platform origin" : Printf("platform joint %d", which);
    return {false, t, "below-base",
            Printf("%s is at z = %.6g m, below monitor.min_joint_height = %.6g m (the base "
                   "plane is z = 0)",
                   part.c_str(), lowest, monitor.min_joint_height)};
  }
  if (monitor.min_conditioning > 0) {  // skip the eigenvalues when off
    const double conditioning = InputMatrixConditioning(model, q);
    if (!(conditioning >= monitor.min_conditioning)) {
      return {false, t, "singular",
              Printf("B(q) has σ_min/σ_max = %.3g, below monitor.min_conditioning = %.3g (near "
                     "a singular configuration of the legs)",
                     conditioning, monitor.min_conditioning)};
    }
  }
  return {};
}

RunStatus CheckEstimateValidity(const FailureMonitor& monitor, const Vector18d& x_hat, double t) {
  return CheckChart(monitor, x_hat(state::kAngle + 1), "estimated", t);
}

void ValidateValidityMonitor(const FailureMonitor& monitor) {
  const double margin = monitor.angle_chart_margin;
  if (!(margin >= 0 && margin < kHalfPi)) {
    throw InvalidParameter("monitor.angle_chart_margin",
                           Printf("must be in [0, π/2) rad (0: off), got %g", margin));
  }
  if (std::isnan(monitor.min_joint_height) ||
      monitor.min_joint_height == std::numeric_limits<double>::infinity()) {
    throw InvalidParameter("monitor.min_joint_height",
                           Printf("must be finite or -.inf (off), got %g", monitor.min_joint_height));
  }
  const double c = monitor.min_conditioning;
  if (!(c >= 0 && c < 1)) {
    throw InvalidParameter("monitor.min_conditioning",
                           Printf("must be in [0, 1) (0: off), got %g", c));
  }
}

}  // namespace stewart
