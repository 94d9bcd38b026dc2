#include "stewart/model/kinematics.h"

#include <cmath>

namespace stewart {

namespace {

// Axis j of the six cross products a_i × b_i (a leg a row, as in LegRows), an
// expression that the caller's product or assignment evaluates in place.
auto CrossAxis(const Matrix6x3d& a, const Matrix6x3d& b, int j) {
  const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
  return a.col(j1).cwiseProduct(b.col(j2)) - a.col(j2).cwiseProduct(b.col(j1));
}

LegRows CalcLegRows(const PlatformModel& model, const Vector6d& q) {
  return CalcLegRows(model, CalcRotation<double>(q.tail<3>()), q.head<3>());
}

}  // namespace

LegRows CalcLegRows(const PlatformModel& model, const Matrix3d& R_WP, const Vector3d& t) {
  // Local copies of R and t (the stores into `legs` could alias them, and
  // each product would reload them) and t added to a column at a time, not
  // leg by leg (Eigen's rowwise() +=), which takes fewer instructions
  // (doc/benchmarks.md, "Measurements behind design choices").
  const Matrix3d R = R_WP;
  const Vector3d t_W = t;
  const Matrix6x3d& p_P = model.p_PP_rows();
  LegRows legs;
  for (int j = 0; j < 3; ++j) {  // axis j of the six legs, two legs an SSE2 instruction
    legs.p_PoPi_W.col(j) = p_P.col(0) * R(j, 0) + p_P.col(1) * R(j, 1) + p_P.col(2) * R(j, 2);
    legs.p_BiPi_W.col(j) =
        (Vector6d::Constant(t_W(j)) + legs.p_PoPi_W.col(j)) - model.p_WB_rows().col(j);
  }
  legs.length = legs.p_BiPi_W.rowwise().squaredNorm().cwiseSqrt();
  return legs;
}

Vector6d CalcLegWrench(const LegRows& legs, const Vector6d& u) {
  const Vector6d u_over_l = u.cwiseQuotient(legs.length);
  Vector6d wrench;
  for (int j = 0; j < 3; ++j) {
    wrench(j) = legs.p_BiPi_W.col(j).dot(u_over_l);
    wrench(3 + j) = CrossAxis(legs.p_PoPi_W, legs.p_BiPi_W, j).dot(u_over_l);
  }
  return wrench;
}

Matrix6d CalcInputMatrix(const LegRows& legs) {
  const Matrix6x3d s = legs.p_BiPi_W.array().colwise() / legs.length.array();  // row i: s_iᵀ
  Matrix6d B;
  B.topRows<3>() = s.transpose();
  for (int j = 0; j < 3; ++j) B.row(3 + j) = CrossAxis(legs.p_PoPi_W, s, j).transpose();
  return B;
}

Vector6d CalcLegLengths(const PlatformModel& model, const Vector6d& q) {
  return CalcLegRows(model, q).length;
}

Matrix6d CalcInputMatrix(const PlatformModel& model, const Vector6d& q) {
  return CalcInputMatrix(CalcLegRows(model, q));
}

Matrix6d CalcLegLengthJacobian(const PlatformModel& model, const Vector6d& q) {
  Matrix6d J;
  CalcLegLengthsAndJacobian(model, q, &J);
  return J;
}

Vector6d CalcLegLengthsAndJacobian(const PlatformModel& model, const Vector6d& q, Matrix6d* J) {
  const AngleCosSin<double> c = CalcAngleCosSin<double>(q.tail<3>());  // R and E share them
  const LegRows legs = CalcLegRows(model, CalcRotation(c), q.head<3>());
  const Matrix6d Bt = CalcInputMatrix(legs).transpose();
  *J = Bt;
  J->rightCols<3>() = Bt.rightCols<3>() * CalcAngularVelocityMap(c);
  return legs.length;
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
