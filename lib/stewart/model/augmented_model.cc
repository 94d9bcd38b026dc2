#include "stewart/model/augmented_model.h"

#include <unsupported/Eigen/AutoDiff>

namespace stewart {
namespace {

template <int N>
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

}  // namespace

Vector18d CalcAugmentedStateDerivative(const PlatformModel& model, const Vector18d& x,
                                       const Vector6d& u) {
  Vector18d x_dot = Vector18d::Zero();
  x_dot.head<12>() = CalcStateDerivative(model, Vector12d(x.head<12>()), u,
                                         Vector3d(x.segment<3>(state::kForce)),
                                         Vector3d(x.segment<3>(state::kPoint)));
  return x_dot;
}

void CalcAugmentedStateDerivativeAndJacobian(const PlatformModel& model, const Vector18d& x,
                                             const Vector6d& u, Vector18d* x_dot, Matrix18d* A) {
  using T = AD<18>;
  Vec<T, 18> xa;
  for (int k = 0; k < 18; ++k) xa(k) = T(x(k), 18, k);
  const Vec<T, 6> ua = u.cast<T>();
  const Vec<T, 12> chi = xa.head<12>();
  const Vec<T, 3> f = xa.segment<3>(state::kForce);
  const Vec<T, 3> r = xa.segment<3>(state::kPoint);
  const Vec<T, 12> d = CalcStateDerivative<T>(model, chi, ua, f, r);
  x_dot->setZero();
  A->setZero();
  for (int i = 0; i < 12; ++i) {
    (*x_dot)(i) = d(i).value();
    A->row(i) = d(i).derivatives().transpose();
  }
}

Matrix18d CalcAugmentedStateJacobian(const PlatformModel& model, const Vector18d& x,
                                     const Vector6d& u) {
  Vector18d x_dot;
  Matrix18d A;
  CalcAugmentedStateDerivativeAndJacobian(model, x, u, &x_dot, &A);
  return A;
}

Vector9d CalcMeasurement(const PlatformModel& model, const Vector18d& x) {
  Vector9d y;
  y.segment<6>(measurement::kLegLengths) = CalcLegLengths(model, x.head<6>());
  y.segment<3>(measurement::kPoint) = x.segment<3>(state::kPoint);
  return y;
}

Matrix9x18d CalcMeasurementJacobian(const PlatformModel& model, const Vector18d& x) {
  Matrix9x18d H = Matrix9x18d::Zero();
  H.block<6, 6>(measurement::kLegLengths, state::kPose) = CalcLegLengthJacobian(model, x.head<6>());
  H.block<3, 3>(measurement::kPoint, state::kPoint).setIdentity();
  return H;
}

PlantJacobians CalcPlantJacobians(const PlatformModel& model, const Vector12d& chi,
                                  const Vector6d& u, const Vector3d& f, const Vector3d& r) {
  using T = AD<18>;  // 12 state + 6 input directions
  Vec<T, 12> chia;
  Vec<T, 6> ua;
  for (int k = 0; k < 12; ++k) chia(k) = T(chi(k), 18, k);
  for (int k = 0; k < 6; ++k) ua(k) = T(u(k), 18, 12 + k);
  const Vec<T, 12> d = CalcStateDerivative<T>(model, chia, ua, f.cast<T>(), r.cast<T>());
  PlantJacobians J;
  for (int i = 0; i < 12; ++i) {
    J.A.row(i) = d(i).derivatives().head<12>().transpose();
    J.D.row(i) = d(i).derivatives().tail<6>().transpose();
  }
  return J;
}

}  // namespace stewart
