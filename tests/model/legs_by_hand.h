// The leg geometry of doc/model.md "Kinematics" (paper eqs 1, 3–5) computed
// here from the joint positions alone, with Eigen's AngleAxis for R_WP: an
// evaluation independent of CalcRotation and CalcLegGeometry, for the tests
// that check the model against it.
#pragma once

#include <array>

#include <Eigen/Geometry>

#include "stewart/model/platform_model.h"
#include "stewart/model/types.h"

namespace stewart::test {

/// R_WP = Rz(θz) Ry(θy) Rx(θx) (eq 1) as a product of AngleAxis rotations.
inline Matrix3d RotationByAngleAxis(const Vector3d& theta) {
  return (Eigen::AngleAxisd(theta(2), Vector3d::UnitZ()) *
          Eigen::AngleAxisd(theta(1), Vector3d::UnitY()) *
          Eigen::AngleAxisd(theta(0), Vector3d::UnitX()))
      .toRotationMatrix();
}

/// E(θ) with ω = E(θ) θ̇: columns Rz Ry e_x, Rz e_y, e_z (eq 2, corrected).
inline Matrix3d AngularVelocityMapByAngleAxis(const Vector3d& theta) {
  const Eigen::AngleAxisd Rz(theta(2), Vector3d::UnitZ());
  const Eigen::AngleAxisd Ry(theta(1), Vector3d::UnitY());
  Matrix3d E;
  E.col(0) = Rz * (Ry * Vector3d::UnitX());
  E.col(1) = Rz * Vector3d::UnitY();
  E.col(2) = Vector3d::UnitZ();
  return E;
}

/// Leg i at pose q = [t; θ] (eqs 3–5).
struct LegByHand {
  Vector3d p_PoPi_W;  // R p_i
  Vector3d s_W;       // unit vector base joint → platform joint
  double length;      // l_i, m
};

inline std::array<LegByHand, kLegs> LegsByHand(const PlatformModel& model, const Vector6d& q) {
  const Matrix3d R_WP = RotationByAngleAxis(q.tail<3>());
  std::array<LegByHand, kLegs> legs;
  for (int i = 0; i < kLegs; ++i) {
    legs[i].p_PoPi_W = R_WP * model.p_PP(i);
    const Vector3d p_BiPi_W = q.head<3>() + legs[i].p_PoPi_W - model.p_WB(i);
    legs[i].length = p_BiPi_W.norm();
    legs[i].s_W = p_BiPi_W / legs[i].length;
  }
  return legs;
}

/// The six leg lengths l(q) (eq 17) from LegsByHand.
inline Vector6d LegLengthsByHand(const PlatformModel& model, const Vector6d& q) {
  const std::array<LegByHand, kLegs> legs = LegsByHand(model, q);
  Vector6d l;
  for (int i = 0; i < kLegs; ++i) l(i) = legs[i].length;
  return l;
}

}  // namespace stewart::test
