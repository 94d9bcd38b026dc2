#include "stewart/sim/validity_monitor.h"

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>

#include "stewart/model/kinematics.h"
#include "stewart/model/number_format.h"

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

Status CheckTrueValidity(const PlatformModel& model, const FailureMonitor& monitor,
                         const Vector6d& q, double t) {
  if (Status s = CheckChart(monitor, q(state::kAngle + 1), "true", t); !s.ok()) return s;
  int which = 0;
  const double lowest = LowestPlatformHeight(model, q, &which);
  if (!(lowest >= monitor.min_joint_height)) {
    const std::string part =
        which == 0 ? "the platform origin" : "platform joint " + std::to_string(which);
    return {StopReason::kBelowBase, t,
            part + " is at z = " + FormatNumber(lowest, 6) + " m, below monitor.min_joint_height = " +
                FormatNumber(monitor.min_joint_height, 6) + " m (the base plane is z = 0)"};
  }
  if (monitor.min_conditioning > 0) {  // skip the eigenvalues when off
    const double conditioning = InputMatrixConditioning(model, q);
    if (!(conditioning >= monitor.min_conditioning)) {
      return {StopReason::kSingular, t,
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
    throw InvalidParameter("monitor.min_joint_height",
                           "must be finite or -.inf (off), got " +
                               FormatNumber(monitor.min_joint_height, 6));
  }
  const double c = monitor.min_conditioning;
  if (!(c >= 0 && c < 1)) {
    throw InvalidParameter("monitor.min_conditioning",
                           "must be in [0, 1) (0: off), got " + FormatNumber(c, 6));
  }
}

}  // namespace stewart
