// Kinematics of the Stewart platform (paper eqs 1–6, doc/model.md "Kinematics").
// The geometric functions are templates on the scalar: the plant, the filter
// and the closed-form Jacobians of model/augmented_model.cc evaluate them in
// double; the controller's linearisation (paper eqs 19–21) evaluates them in
// Eigen's AutoDiff scalar (CalcAutoDiffJ_chidot_chi_u).
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>

#include <Eigen/Dense>

#include "stewart/common/status.h"
#include "stewart/model/platform_model.h"
#include "stewart/model/types.h"

namespace stewart {

/// (cos a, sin a), for the angles of θ = (α, β, γ) = (θx, θy, θz).
template <typename T>
std::pair<T, T> CosSin(const T& a) {
  using std::cos;
  using std::sin;
  return {cos(a), sin(a)};
}

/// The cosines and sines of θ = (α, β, γ), each computed once: R_WP (eq 1)
/// uses all six, E(θ) and θ̇ = E⁻¹ ω (eq 2) those of β and γ.
template <typename T>
struct AngleCosSin {
  T ca, sa;  // α = θx
  T cb, sb;  // β = θy
  T cg, sg;  // γ = θz
};

/// Those of β and γ only (α's left at cos 0 = 1, sin 0 = 0): E(θ) and θ̇ do
/// not depend on θx.
template <typename T>
AngleCosSin<T> CalcAngleCosSinYZ(const Vec<T, 3>& theta) {
  const auto [cb, sb] = CosSin(theta(1));
  const auto [cg, sg] = CosSin(theta(2));
  return {T(1), T(0), cb, sb, cg, sg};
}

template <typename T>
AngleCosSin<T> CalcAngleCosSin(const Vec<T, 3>& theta) {
  AngleCosSin<T> c = CalcAngleCosSinYZ<T>(theta);
  std::tie(c.ca, c.sa) = CosSin(theta(0));
  return c;
}

/// R_WP = Rz(θz)·Ry(θy)·Rx(θx): maps P into W (paper eq 1 with erratum 1).
template <typename T>
Mat<T, 3, 3> CalcRotation(const AngleCosSin<T>& c) {
  Mat<T, 3, 3> R;
  R << c.cg * c.cb, c.cg * c.sb * c.sa - c.sg * c.ca, c.cg * c.sb * c.ca + c.sg * c.sa,  //
      c.sg * c.cb, c.sg * c.sb * c.sa + c.cg * c.ca, c.sg * c.sb * c.ca - c.cg * c.sa,   //
      -c.sb, c.cb * c.sa, c.cb * c.ca;
  return R;
}

template <typename T>
Mat<T, 3, 3> CalcRotation(const Vec<T, 3>& theta) {
  return CalcRotation<T>(CalcAngleCosSin<T>(theta));
}

/// E(θ) with ω = E(θ) θ̇, ω in W: columns Rz·Ry·e_x, Rz·e_y, e_z (doc/model.md,
/// erratum 2: ω ≠ θ̇ away from θ = 0).
template <typename T>
Mat<T, 3, 3> CalcAngularVelocityMap(const AngleCosSin<T>& c) {
  Mat<T, 3, 3> E;
  E << c.cg * c.cb, -c.sg, T(0),  //
      c.sg * c.cb, c.cg, T(0),    //
      -c.sb, T(0), T(1);
  return E;
}

template <typename T>
Mat<T, 3, 3> CalcAngularVelocityMap(const Vec<T, 3>& theta) {
  return CalcAngularVelocityMap<T>(CalcAngleCosSinYZ<T>(theta));
}

/// θ̇ = E(θ)⁻¹ ω in closed form (doc/model.md eq 2, corrected; singular at
/// θy = ±90°, where cos θy = 0).
template <typename T>
Vec<T, 3> CalcAngleRates(const AngleCosSin<T>& c, const Vec<T, 3>& w_WP_W) {
  Vec<T, 3> theta_dot;
  theta_dot(0) = (c.cg * w_WP_W(0) + c.sg * w_WP_W(1)) / c.cb;
  theta_dot(1) = -c.sg * w_WP_W(0) + c.cg * w_WP_W(1);
  theta_dot(2) = w_WP_W(2) + c.sb * theta_dot(0);
  return theta_dot;
}

template <typename T>
Vec<T, 3> CalcAngleRates(const Vec<T, 3>& theta, const Vec<T, 3>& w_WP_W) {
  return CalcAngleRates<T>(CalcAngleCosSinYZ<T>(theta), w_WP_W);
}

/// Everything the legs define at one pose q (paper eqs 3–6). Points: Po the
/// platform origin, Bi base joint i (L_i of the paper), Pi platform joint i.
template <typename T>
struct LegGeometry {
  Mat<T, 3, 3> R_WP;                          // rotation P → W (eq 1)
  std::array<Vec<T, 3>, kLegs> p_PoPi_W;      // R p_i: platform origin → joint i, in W (eq 3)
  std::array<Vec<T, 3>, kLegs> p_BiPi_W;      // leg vector S_i = P_i − L_i, in W (eq 4)
  Vec<T, kLegs> length;                       // l_i = |S_i|, m (eqs 4, 17)
  std::array<Vec<T, 3>, kLegs> p_hat_BiPi_W;  // unit leg vector s_i = S_i / l_i, in W (eq 5)
  Mat<T, 6, kLegs> B;                         // Plücker matrix [s_i; (R p_i) × s_i] (eq 6)
};

/// Leg vectors, lengths, unit vectors and B(q) at pose q = [t; θ] (eqs 3–6).
template <typename T>
LegGeometry<T> CalcLegGeometry(const PlatformModel& model, const Vec<T, 6>& q) {
  LegGeometry<T> g;
  const Vec<T, 3> t = q.template head<3>();
  g.R_WP = CalcRotation<T>(q.template tail<3>());
  for (int i = 0; i < kLegs; ++i) {
    g.p_PoPi_W[i] = g.R_WP * model.p_PP(i).template cast<T>();
    g.p_BiPi_W[i] = t + g.p_PoPi_W[i] - model.p_WB(i).template cast<T>();
    g.length(i) = g.p_BiPi_W[i].norm();
    g.p_hat_BiPi_W[i] = g.p_BiPi_W[i] / g.length(i);
    g.B.col(i).template head<3>() = g.p_hat_BiPi_W[i];
    g.B.col(i).template tail<3>() = g.p_PoPi_W[i].cross(g.p_hat_BiPi_W[i]);
  }
  return g;
}

/// The six legs at one pose, in double, each 3-vector of a leg a row of a
/// 6×3 matrix (the quantities of LegGeometry that χ̇ needs, eqs 3–4): each
/// axis of the six legs is one vector, which the compiler computes two legs to
/// an SSE2 instruction. The fast path of the plant, the filter and the sensors
/// (CalcStateDerivative(double), CalcLegLengths, CalcInputMatrix); the template
/// CalcLegGeometry stays the reference (tests/model/kinematics_test.cc).
struct LegRows {
  Matrix6x3d p_PoPi_W;  // row i: R p_i, platform origin → joint i, in W (eq 3)
  Matrix6x3d p_BiPi_W;  // row i: S_i = t + R p_i − L_i, in W (eq 4)
  Vector6d length;      // l_i = |S_i|, m (eqs 4, 17)
};

/// The legs at the pose with rotation R_WP (CalcRotation) and position t.
LegRows CalcLegRows(const PlatformModel& model, const Matrix3d& R_WP, const Vector3d& t);

/// The leg wrench B(q) u = [Σ u_i s_i; Σ (R p_i) × u_i s_i] (eq 6) from the legs
/// alone, without forming B: u_i s_i = (u_i / l_i) S_i.
Vector6d CalcLegWrench(const LegRows& legs, const Vector6d& u);

/// B = [s_i; (R p_i) × s_i] column by column (eq 6) from the legs.
Matrix6d CalcInputMatrix(const LegRows& legs);

/// Inverse kinematics: the six leg lengths l(q) (m) at pose q (paper eq 17).
Vector6d CalcLegLengths(const PlatformModel& model, const Vector6d& q);

/// B(q) (6×6): leg forces u (N) → wrench [force; moment about the platform
/// origin] on the platform, in W (paper eq 6).
Matrix6d CalcInputMatrix(const PlatformModel& model, const Vector6d& q);

/// J_l_q = ∂l/∂q (6×6) = Bᵀ · diag(I₃, E(θ)): row i is [s_iᵀ, M_iᵀ E(θ)]
/// (doc/model.md erratum 7). Bᵀ alone maps the twist [ṫ; ω] to l̇.
Matrix6d CalcLegLengthJacobian(const PlatformModel& model, const Vector6d& q);

/// CalcLegLengths and (into *J) CalcLegLengthJacobian from one evaluation of
/// the rotation and the legs: the same values, bit for bit (the filters'
/// measurement model, which needs both every update).
Vector6d CalcLegLengthsAndJacobian(const PlatformModel& model, const Vector6d& q, Matrix6d* J);

/// Options of the forward-kinematics Newton solver.
struct ForwardKinematicsOptions {
  int max_iterations = 50;
  double tolerance = 1e-13;  // m, max |l(q) − l_meas| at which to stop
};

/// Result of forward kinematics: an expected numerical outcome, not an exception.
struct ForwardKinematicsResult {
  Vector6d q = Vector6d::Zero();  // pose found (the last iterate when not converged)
  int iterations = 0;
  double residual = 0;  // m, max |l(q) − l_meas| at q
  Status status;        // ok when converged, else kPose with why it did not
};

/// Forward kinematics: the pose whose leg lengths are `lengths` (m), by
/// Newton's method with backtracking on l(q) − l_meas = 0, started from `q0`.
ForwardKinematicsResult SolveForwardKinematics(const PlatformModel& model, const Vector6d& lengths,
                                               const Vector6d& q0,
                                               const ForwardKinematicsOptions& options = {});

}  // namespace stewart
