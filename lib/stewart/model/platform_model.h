// The reference platform of doc/model.md ("Reference platform (defaults)"):
// geometry, mass and inertia. PlatformParameters is the plain, user-facing
// struct; PlatformModel is built from it once, validated, and never changes.
#pragma once

#include <array>
#include <stdexcept>
#include <string>

#include "stewart/common/user_error.h"
#include "stewart/model/types.h"

namespace stewart {

/// User-facing parameters with the reference platform as defaults
/// (doc/model.md, table "Reference platform (defaults)").
struct PlatformParameters {
  double base_radius = 0.6;      // m, base joints in the plane z = 0 of W
  double platform_radius = 0.4;  // m, platform joints in the plane z = 0 of P
  std::array<double, 6> base_angles_deg{-10, 10, 110, 130, 230, 250};
  std::array<double, 6> platform_angles_deg{-50, 50, 70, 170, 190, 290};
  std::array<double, 6> home{0, 0, 1.0, 0, 0, 0};   // t (m), θ (rad)
  double mass = 1.5;                                // kg
  std::array<double, 3> inertia{0.28, 0.28, 0.56};  // kg·m², principal, about the CoM, in P
  double gravity = 9.81;                            // m/s²

  /// Throws InvalidParameter naming the offending field when a value is out
  /// of its physical range: non-positive mass or radius, an inertia that is
  /// not positive or violates the triangle inequality (equality, a thin
  /// plate, is accepted), negative gravity, coincident joints, or a home pose
  /// where B(q) is singular or badly conditioned.
  void Validate() const;
};

/// Immutable model: joint positions, mass, inertia, gravity and the home pose.
class PlatformModel {
 public:
  /// Validates `params` (see PlatformParameters::Validate) and builds the model.
  explicit PlatformModel(const PlatformParameters& params = {});

  const PlatformParameters& parameters() const { return params_; }
  /// Base joint i, L_i, in W (m).
  const Vector3d& p_WB(int i) const { return p_WB_[i]; }
  /// Platform joint i, p_i, in P (m).
  const Vector3d& p_PP(int i) const { return p_PP_[i]; }
  /// All six L_i, row i = p_WB(i)ᵀ, and all six p_i, row i = p_PP(i)ᵀ: the
  /// layout of CalcLegRows, which treats each axis of the six legs as one
  /// vector.
  const Matrix6x3d& p_WB_rows() const { return p_WB_rows_; }
  const Matrix6x3d& p_PP_rows() const { return p_PP_rows_; }
  double mass() const { return params_.mass; }
  /// Inertia about the centre of mass in P, I (kg·m²): diagonal, P's axes
  /// being the principal axes (PlatformParameters::inertia), which the double
  /// CalcStateDerivative uses (I ω_P as a product of diagonals).
  const Matrix3d& I_P() const { return I_P_; }
  /// I⁻¹ in P.
  const Matrix3d& I_P_inv() const { return I_P_inv_; }
  double gravity() const { return params_.gravity; }
  /// Home pose q₀ = [t; θ].
  const Vector6d& home() const { return home_; }

 private:
  PlatformParameters params_;
  std::array<Vector3d, kLegs> p_WB_;
  std::array<Vector3d, kLegs> p_PP_;
  Matrix6x3d p_WB_rows_;
  Matrix6x3d p_PP_rows_;
  Matrix3d I_P_;
  Matrix3d I_P_inv_;
  Vector6d home_;
};

}  // namespace stewart
