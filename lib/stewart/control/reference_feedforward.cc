#include "stewart/control/reference_feedforward.h"

#include <stdexcept>

#include <Eigen/LU>

#include "stewart/model/kinematics.h"

namespace stewart {

Vector6d CalcReferenceFeedforward(const PlatformModel& model, const Vector6d& u0,
                                  const Vector6d& q_ref, const Vector6d& twist,
                                  const Vector6d& acceleration) {
  const Matrix3d R = CalcRotation<double>(q_ref.tail<3>());
  const Matrix3d I_W = R * model.I_P() * R.transpose();
  const Vector3d w = twist.tail<3>();
  Vector6d wrench;
  wrench.head<3>() = model.mass() * acceleration.head<3>();
  wrench(2) += model.mass() * model.gravity();
  wrench.tail<3>() = I_W * acceleration.tail<3>() + w.cross(I_W * w);
  const Eigen::FullPivLU<Matrix6d> lu(CalcInputMatrix(model, q_ref));
  if (!lu.isInvertible()) {
    throw std::runtime_error(
        "CalcReferenceFeedforward: B(q) is singular at the reference pose; the reference "
        "feedforward is undefined");
  }
  return lu.solve(wrench) - u0;
}

}  // namespace stewart
