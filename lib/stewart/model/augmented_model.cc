#include "stewart/model/augmented_model.h"

#include <unsupported/Eigen/AutoDiff>

namespace stewart {
namespace {

template <int N>
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

// [a]×: the matrix with [a]× b = a × b.
Matrix3d Skew(const Vector3d& a) {
  Matrix3d a_cross;
  a_cross << 0, -a(2), a(1),  //
      a(2), 0, -a(0),         //
      -a(1), a(0), 0;
  return a_cross;
}

}  // namespace

Vector18d CalcAugmentedStateDerivative(const PlatformModel& model, const Vector18d& x,
                                       const Vector6d& u) {
  Vector18d x_dot = Vector18d::Zero();
  x_dot.head<12>() =
      CalcStateDerivative(model, Vector12d(x.head<12>()), u, Vector3d(x.segment<3>(state::kForce)),
                          Vector3d(x.segment<3>(state::kPoint)));
  return x_dot;
}

// The closed form of ∂χ̇/∂x, x = [t; θ; ṫ; ω; f; r], all vectors in W
// (replaces the paper's eqs 32–36, doc/model.md errata 4–5). Per leg i
// (doc/model.md "Kinematics", eqs 3–6): p_i = R p_i^P (p_PoPi_W), the leg
// S_i = t + p_i − L_i, l_i = |S_i|, s_i = S_i / l_i, and
// G_i = u_i ∂s_i/∂S_i = u_i (I − s_i s_iᵀ) / l_i.
//
// A rotation of the platform by a small rotation vector δφ (in W) changes R to
// (I + [δφ]×) R, and δφ = E(θ) δθ (eq 2, corrected); so ∂/∂θ = ∂/∂φ · E. The
// leg wrench F = Σ u_i s_i, M = Σ u_i p_i × s_i (B u, eq 6) has
//   ∂F/∂t = Σ G_i,          ∂F/∂φ = −Σ G_i [p_i]×,
//   ∂M/∂t = Σ [p_i]× G_i,   ∂M/∂φ = Σ (u_i [s_i]× [p_i]× − [p_i]× G_i [p_i]×).
// With m_i = p_i × s_i, a_i = u_i / l_i, [a]× [b]× = b aᵀ − (a·b) I and
// sᵀ [p]× = −(p × s)ᵀ these are sums of outer products:
//   ∂F/∂t = Σ a_i (I − s_i s_iᵀ),   ∂M/∂t = Σ a_i ([p_i]× − m_i s_iᵀ) = (∂F/∂φ)ᵀ,
//   ∂M/∂φ = Σ (u_i (p_i s_iᵀ − (s_i·p_i) I) − a_i (p_i p_iᵀ − |p_i|² I + m_i m_iᵀ)).
// The angular acceleration α = I'⁻¹ N, N = M + r × f − ω × h, h = I' ω
// (eq 11b), with δI' = [δφ]× I' − I' [δφ]× (and likewise for I'⁻¹), has
//   ∂α/∂φ = −[α]× + I'⁻¹ ([N]× + ∂M/∂φ + [ω]× [h]× − [ω]× I' [ω]×),
//   ∂α/∂t = I'⁻¹ ∂M/∂t,   ∂α/∂ω = I'⁻¹ ([h]× − [ω]× I'),
//   ∂α/∂f = I'⁻¹ [r]×,    ∂α/∂r = −I'⁻¹ [f]×,
// and (eq 11a) ∂v̇/∂(t, φ) = ∂F/∂(t, φ) / m, ∂v̇/∂f = I / m. The angle rates
// of CalcAngleRates, θ̇x = (cγ ωx + sγ ωy)/cβ, θ̇y = −sγ ωx + cγ ωy,
// θ̇z = ωz + sβ θ̇x, differentiate term by term (they do not depend on θx).
Matrix12x18d CalcClosedFormJ_chidot_x(const PlatformModel& model, const Vector12d& chi,
                                      const Vector6d& u, const Vector3d& f, const Vector3d& r) {
  using namespace state;
  const Vector3d w_WP_W = chi.segment<3>(kAngularVelocity);
  const AngleCosSin<double> c = CalcAngleCosSin<double>(chi.segment<3>(kAngle));  // once for all
  const Matrix3d R_WP = CalcRotation(c);
  const LegRows legs = CalcLegRows(model, R_WP, chi.segment<3>(kPosition));
  const Matrix3d I_W = R_WP * model.I_P() * R_WP.transpose();  // I' (eq 10)
  const Matrix3d I_W_inv = R_WP * model.I_P_inv() * R_WP.transpose();

  // The sums over the legs as products of 3×6 and 6×3 matrices (the
  // identities are in the comment above); a_i = u_i / l_i. With the sines
  // of θ computed once and CalcLegRows, this is cheaper than per-leg 3×3
  // products of [p_i]× (doc/benchmarks.md, "Measurements behind design
  // choices").
  const Matrix6d B = CalcInputMatrix(legs);  // column i: [s_i; m_i]
  const auto s = B.topRows<3>();
  const auto m = B.bottomRows<3>();
  const Matrix6x3d& p = legs.p_PoPi_W;  // row i: p_iᵀ
  const Vector6d a = u.cwiseQuotient(legs.length);
  const Mat<double, 6, 3> a_st = a.asDiagonal() * s.transpose();  // row i: a_i s_iᵀ
  const Matrix3d dF_dt = a.sum() * Matrix3d::Identity() - s * a_st;
  const Matrix3d dM_dt = Skew(p.transpose() * a) - m * a_st;
  const Matrix3d dF_dphi = dM_dt.transpose();
  const Mat<double, 6, 3> a_p = a.asDiagonal() * p;  // row i: a_i p_iᵀ
  const Matrix3d dM_dphi =
      p.transpose() * (u.asDiagonal() * s.transpose()) - m * (a.asDiagonal() * m.transpose()) -
      p.transpose() * a_p +
      (a_p.cwiseProduct(p).sum() - (s.transpose().cwiseProduct(p).rowwise().sum()).dot(u)) *
          Matrix3d::Identity();
  Vector3d net_moment = r.cross(f) + m * u;  // N, completed below
  const Vector3d h = I_W * w_WP_W;
  net_moment -= w_WP_W.cross(h);
  const Vector3d alpha = I_W_inv * net_moment;
  const Matrix3d w_cross = Skew(w_WP_W);  // [ω]×
  const Matrix3d E = CalcAngularVelocityMap(c);

  const double cb = c.cb, tb = c.sb / c.cb, cg = c.cg, sg = c.sg;
  const Vector3d theta_dot = CalcAngleRates(c, w_WP_W);

  Matrix12x18d J_chidot_x = Matrix12x18d::Zero();
  J_chidot_x.block<3, 3>(kPosition, kVelocity).setIdentity();
  J_chidot_x.block<3, 3>(kAngle, kAngle) << 0, theta_dot(0) * tb, theta_dot(1) / cb,  //
      0, 0, -theta_dot(0) * cb,                                                       //
      0, theta_dot(0) / cb, theta_dot(1) * tb;
  J_chidot_x.block<3, 3>(kAngle, kAngularVelocity) << cg / cb, sg / cb, 0,  //
      -sg, cg, 0,                                                           //
      tb * cg, tb * sg, 1;
  const double inv_mass = 1.0 / model.mass();
  J_chidot_x.block<3, 3>(kVelocity, kPosition) = dF_dt * inv_mass;
  J_chidot_x.block<3, 3>(kVelocity, kAngle) = (dF_dphi * E) * inv_mass;
  J_chidot_x.block<3, 3>(kVelocity, kForce) = Matrix3d::Identity() * inv_mass;
  J_chidot_x.block<3, 3>(kAngularVelocity, kPosition) = I_W_inv * dM_dt;
  J_chidot_x.block<3, 3>(kAngularVelocity, kAngle) =
      (I_W_inv * (Skew(net_moment) + dM_dphi + w_cross * Skew(h) - w_cross * I_W * w_cross) -
       Skew(alpha)) *
      E;
  J_chidot_x.block<3, 3>(kAngularVelocity, kAngularVelocity) = I_W_inv * (Skew(h) - w_cross * I_W);
  J_chidot_x.block<3, 3>(kAngularVelocity, kForce) = I_W_inv * Skew(r);
  J_chidot_x.block<3, 3>(kAngularVelocity, kPoint) = -I_W_inv * Skew(f);
  return J_chidot_x;
}

Matrix18d CalcClosedFormJ_xdot_x(const PlatformModel& model, const Vector18d& x,
                                 const Vector6d& u) {
  Matrix18d A;
  A.topRows<12>() = CalcClosedFormJ_chidot_x(model, x.head<12>(), u, x.segment<3>(state::kForce),
                                             x.segment<3>(state::kPoint));
  A.bottomRows<6>().setZero();  // ḟ = ṙ = 0
  return A;
}

Vector9d CalcMeasurement(const PlatformModel& model, const Vector18d& x) {
  Vector9d y;
  y.segment<6>(measurement::kLegLengths) = CalcLegLengths(model, x.head<6>());
  y.segment<3>(measurement::kPoint) = x.segment<3>(state::kPoint);
  return y;
}

Matrix9x18d CalcMeasurementJacobian(const PlatformModel& model, const Vector18d& x) {
  Matrix9x18d H;
  CalcMeasurementAndJacobian(model, x, &H);
  return H;
}

Vector9d CalcMeasurementAndJacobian(const PlatformModel& model, const Vector18d& x,
                                    Matrix9x18d* H) {
  Matrix6d J_l;
  Vector9d y;
  y.segment<6>(measurement::kLegLengths) = CalcLegLengthsAndJacobian(model, x.head<6>(), &J_l);
  y.segment<3>(measurement::kPoint) = x.segment<3>(state::kPoint);
  H->setZero();
  H->block<6, 6>(measurement::kLegLengths, state::kPose) = J_l;
  H->block<3, 3>(measurement::kPoint, state::kPoint).setIdentity();
  return y;
}

PlantJacobians CalcAutoDiffJ_chidot_chi_u(const PlatformModel& model, const Vector12d& chi,
                                          const Vector6d& u, const Vector3d& f, const Vector3d& r) {
  using T = AD<18>;  // 12 state + 6 input directions
  Vec<T, 12> chi_ad;
  Vec<T, 6> u_ad;
  for (int k = 0; k < 12; ++k) chi_ad(k) = T(chi(k), 18, k);
  for (int k = 0; k < 6; ++k) u_ad(k) = T(u(k), 18, 12 + k);
  const Vec<T, 12> chi_dot = CalcStateDerivative<T>(model, chi_ad, u_ad, f.cast<T>(), r.cast<T>());
  PlantJacobians J;
  for (int i = 0; i < 12; ++i) {
    J.A.row(i) = chi_dot(i).derivatives().head<12>().transpose();  // J_chidot_chi
    J.D.row(i) = chi_dot(i).derivatives().tail<6>().transpose();   // J_chidot_u
  }
  return J;
}

}  // namespace stewart
