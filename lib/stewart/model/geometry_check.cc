#include "stewart/model/geometry_check.h"

#include <cstdio>

#include <Eigen/SVD>

#include "stewart/model/kinematics.h"

namespace stewart {

double HomeConditioning(const PlatformModel& model) {
  const LegGeometry<double> g = CalcLegGeometry<double>(model, model.home());
  const Eigen::JacobiSVD<Matrix6d> svd(g.B);
  return svd.singularValues()(5) / svd.singularValues()(0);
}

std::string HomeConditioningProblem(const PlatformModel& model) {
  const double ratio = HomeConditioning(model);
  if (ratio >= kMinHomeConditioning) return "";
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "the legs are nearly degenerate at the home pose: B(q0) has sigma_min/sigma_max "
                "= %.3g (the reference platform has 0.154; at least %g is required)",
                ratio, kMinHomeConditioning);
  return buf;
}

}  // namespace stewart
