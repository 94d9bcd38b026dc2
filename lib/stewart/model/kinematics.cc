#include "stewart/model/kinematics.h"

#include <cmath>

namespace stewart {

Vector6d CalcLegLengths(const PlatformModel& model, const Vector6d& q) {
  return CalcLegGeometry<double>(model, q).length;
}

Matrix6d CalcInputMatrix(const PlatformModel& model, const Vector6d& q) {
  return CalcLegGeometry<double>(model, q).B;
}

Matrix6d CalcLegLengthJacobian(const PlatformModel& model, const Vector6d& q) {
  const Matrix6d Bt = CalcInputMatrix(model, q).transpose();
  Matrix6d J = Bt;
  J.rightCols<3>() = Bt.rightCols<3>() * CalcAngularVelocityMap<double>(q.tail<3>());
  return J;
}

ForwardKinematicsResult SolveForwardKinematics(const PlatformModel& model, const Vector6d& lengths,
                                               const Vector6d& q0,
                                               const ForwardKinematicsOptions& options) {
  ForwardKinematicsResult result;
  result.q = q0;
  Vector6d e = CalcLegLengths(model, result.q) - lengths;
  result.residual = e.cwiseAbs().maxCoeff();
  for (; result.iterations < options.max_iterations; ++result.iterations) {
    if (result.residual <= options.tolerance) return result;
    const Matrix6d J = CalcLegLengthJacobian(model, result.q);
    const Eigen::FullPivLU<Matrix6d> lu(J);
    if (!lu.isInvertible()) {
      result.status = {StopReason::kPose, 0, "leg-length Jacobian is singular"};
      return result;
    }
    const Vector6d step = lu.solve(e);
    // Backtracking: halve the Newton step until the residual decreases.
    double alpha = 1.0;
    bool decreased = false;
    for (int k = 0; k < 30; ++k, alpha *= 0.5) {
      const Vector6d q_try = result.q - alpha * step;
      const Vector6d e_try = CalcLegLengths(model, q_try) - lengths;
      if (e_try.allFinite() && e_try.norm() < e.norm()) {
        result.q = q_try;
        e = e_try;
        decreased = true;
        break;
      }
    }
    result.residual = e.cwiseAbs().maxCoeff();
    if (!decreased) {
      if (result.residual <= options.tolerance) return result;
      result.status = {StopReason::kPose, 0,
                       "no descent along the Newton step: the leg lengths are not reachable"};
      return result;
    }
  }
  if (!(result.residual <= options.tolerance)) {
    result.status = {StopReason::kPose, 0,
                     "no convergence in " + std::to_string(options.max_iterations) + " iterations"};
  }
  return result;
}

}  // namespace stewart
