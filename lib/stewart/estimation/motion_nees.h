// NEES of the 12 motion states (pose and twist) of an 18-state estimate:
// eᵀ P_χχ⁻¹ e, e = χ̂ − χ, from the motion block of the full covariance
// (doc/model.md "Multiple hypotheses": the consistency the Monte Carlo
// checks against χ²(12)). NaN when that block is not positive definite.
#pragma once

#include <limits>

#include "stewart/common/small_cholesky.h"
#include "stewart/model/types.h"

namespace stewart {

inline double MotionNees(const Vector18d& x_hat, const Vector12d& chi, const Matrix18d& P) {
  const Vector12d e = x_hat.head<12>() - chi;
  Matrix12d L = P.topLeftCorner<12, 12>();
  if (!FactorCholeskyInPlace(&L)) return std::numeric_limits<double>::quiet_NaN();
  return InverseQuadraticForm(L, e);
}

/// The same NEES from the lower Cholesky factor L of the motion block
/// (EstimatorUpdate::motion_factor; the leading 12×12 block of the whole
/// P's factor is, bit for bit, the motion block's), so that the value is
/// MotionNees's bit for bit, without a second factorisation of the motion
/// block every sample.
inline double MotionNeesFromFactor(const Vector18d& x_hat, const Vector12d& chi,
                                   const Matrix12d& L) {
  const Vector12d e = x_hat.head<12>() - chi;
  return InverseQuadraticForm(L, e);
}

}  // namespace stewart
