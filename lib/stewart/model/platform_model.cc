#include "stewart/model/platform_model.h"

#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "stewart/common/math_constants.h"
#include "stewart/model/kinematics.h"

namespace stewart {
namespace {

Vector3d JointOnCircle(double radius, double angle_deg) {
  const double a = angle_deg * kPi / 180.0;
  return Vector3d(radius * std::cos(a), radius * std::sin(a), 0.0);
}

std::string Str(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

void RequirePositiveFinite(const std::string& field, double v) {
  if (!std::isfinite(v) || !(v > 0)) {
    throw InvalidParameter(field, "must be a positive finite number, got " + Str(v));
  }
}

// Joints closer than this (relative to the radius) count as coincident.
constexpr double kCoincidentRelative = 1e-9;
// B(q₀) with a larger condition number is treated as degenerate: above it a
// leg-force solve loses more than 8 of double's 16 digits.
constexpr double kMaxConditionB = 1e8;

void RequireDistinct(const std::string& field, const std::array<Vector3d, kLegs>& p,
                     double radius) {
  for (int i = 0; i < kLegs; ++i) {
    for (int j = i + 1; j < kLegs; ++j) {
      if ((p[i] - p[j]).norm() <= kCoincidentRelative * radius) {
        throw InvalidParameter(field, "joints " + std::to_string(i + 1) + " and " +
                                          std::to_string(j + 1) + " coincide");
      }
    }
  }
}

}  // namespace

void PlatformParameters::Validate() const {
  RequirePositiveFinite("platform.base_radius", base_radius);
  RequirePositiveFinite("platform.platform_radius", platform_radius);
  RequirePositiveFinite("platform.mass", mass);
  for (int k = 0; k < 3; ++k) {
    RequirePositiveFinite("platform.inertia[" + std::to_string(k) + "]", inertia[k]);
  }
  // Principal moments of a rigid body obey the triangle inequality; equality
  // (a thin plate, I_zz = I_xx + I_yy) is physical and accepted up to rounding.
  for (int k = 0; k < 3; ++k) {
    const double a = inertia[k], b = inertia[(k + 1) % 3], c = inertia[(k + 2) % 3];
    if (a > (b + c) * (1 + 1e-12)) {
      throw InvalidParameter("platform.inertia",
                             "principal moments violate the triangle inequality: " + Str(a) +
                                 " > " + Str(b) + " + " + Str(c));
    }
  }
  if (!std::isfinite(gravity) || gravity < 0) {
    throw InvalidParameter("platform.gravity", "must be finite and >= 0, got " + Str(gravity));
  }
  for (int k = 0; k < 6; ++k) {
    if (!std::isfinite(home[k]) || !std::isfinite(base_angles_deg[k]) ||
        !std::isfinite(platform_angles_deg[k])) {
      throw InvalidParameter("platform", "home pose and joint angles must be finite");
    }
  }
  std::array<Vector3d, kLegs> base, plat;
  for (int i = 0; i < kLegs; ++i) {
    base[i] = JointOnCircle(base_radius, base_angles_deg[i]);
    plat[i] = JointOnCircle(platform_radius, platform_angles_deg[i]);
  }
  RequireDistinct("platform.base_angles_deg", base, base_radius);
  RequireDistinct("platform.platform_angles_deg", plat, platform_radius);
}

PlatformModel::PlatformModel(const PlatformParameters& params) : params_(params) {
  params_.Validate();
  for (int i = 0; i < kLegs; ++i) {
    p_WB_[i] = JointOnCircle(params_.base_radius, params_.base_angles_deg[i]);
    p_PP_[i] = JointOnCircle(params_.platform_radius, params_.platform_angles_deg[i]);
    p_WB_rows_.row(i) = p_WB_[i].transpose();
    p_PP_rows_.row(i) = p_PP_[i].transpose();
  }
  I_P_ = Vector3d(params_.inertia[0], params_.inertia[1], params_.inertia[2]).asDiagonal();
  I_P_inv_ = I_P_.inverse();
  for (int k = 0; k < 6; ++k) home_(k) = params_.home[k];

  // The home pose must have positive leg lengths and a well-conditioned B.
  const LegGeometry<double> g = CalcLegGeometry<double>(*this, home_);
  for (int i = 0; i < kLegs; ++i) {
    if (!(g.length(i) > kCoincidentRelative * params_.base_radius)) {
      throw InvalidParameter("platform.home",
                             "leg " + std::to_string(i + 1) + " has zero length at the home pose");
    }
  }
  const Eigen::JacobiSVD<Matrix6d> svd(g.B);
  const double cond = svd.singularValues()(0) / svd.singularValues()(5);
  if (!(cond < kMaxConditionB)) {
    throw InvalidParameter("platform.home",
                           "the legs are degenerate at the home pose: B(q0) has condition number " +
                               Str(cond) + " (limit " + Str(kMaxConditionB) + ")");
  }
}

}  // namespace stewart
