// A floor on what a filter believes it knows of the pose when its encoders
// round more coarsely than their noise dithers (doc/model.md "The filter's
// beliefs about its sensors"): with σ < q/2 the rounding error of a leg is
// a bias that stays while the leg rests, not the white noise R assumes, so
// averaging it over many samples does not shrink it. The pose block of P is
// kept at least q²/12 along each leg: J_l P_qq J_lᵀ has a diagonal ≥ q²/12.
// mh-ekf's hypotheses take it (an overconfident no-force filter meets every
// quantum a leg crosses as a surprise a force explains: false alarms); the
// single ekf does not (the floor slows its force estimate, doc/model.md).
// mh_ekf_filters.h applies it to a hypothesis's filter.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

#include "stewart/model/kinematics.h"

namespace stewart {

/// The variance (m²) each leg's direction of the pose covariance is kept
/// above: q²/12 when the sensors round by q > 0 more coarsely than their
/// noise σ dithers (σ < q/2), else 0 (no floor).
inline double LegVarianceFloor(double leg_length_std, double resolution) {
  return resolution > 0 && leg_length_std < resolution / 2 ? resolution * resolution / 12 : 0.0;
}

/// Raises the pose block P_qq (the leading 6×6 of P, [t; θ]) at `pose` so
/// that the variance of every leg length it implies, (J_l P_qq J_lᵀ)_ii, is
/// at least `floor`: P_qq += J_l⁻¹ diag(max(0, floor − (J_l P_qq J_lᵀ)_ii))
/// J_l⁻ᵀ, a positive semi-definite addition (P stays symmetric positive
/// semi-definite). Returns true if P changed. J_l is invertible wherever the
/// run's conditioning monitor lets it go.
template <int n>
bool FloorLegVariance(const PlatformModel& model, const Vector6d& pose, double floor,
                      Eigen::Matrix<double, n, n>* P) {
  if (!(floor > 0)) return false;
  Matrix6d J_l;
  CalcLegLengthsAndJacobian(model, pose, &J_l);
  const Matrix6d P_qq = P->template topLeftCorner<6, 6>();
  const Vector6d leg_variance = (J_l * P_qq * J_l.transpose()).diagonal();
  const Vector6d deficit = (floor - leg_variance.array()).max(0.0).matrix();
  if (!(deficit.array() > 0).any()) return false;
  const Matrix6d J_inv = J_l.partialPivLu().inverse();
  const Matrix6d added = J_inv * deficit.asDiagonal() * J_inv.transpose();
  P->template topLeftCorner<6, 6>() += 0.5 * (added + added.transpose());
  return true;
}

}  // namespace stewart
