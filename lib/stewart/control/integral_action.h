// Integral action on the pose (doc/model.md "Integral action"): the plant
// linearised at home augmented with ξ̇ = q_ref − q̂, its pole placement with
// controllability indices 3 or its LQI, and the discretised integrator with
// conditional integration against wind-up.
#pragma once

#include <array>
#include <complex>
#include <optional>

#include "stewart/control/lqr.h"
#include "stewart/control/pole_placement.h"
#include "stewart/model/augmented_model.h"
#include "stewart/model/types.h"

namespace stewart {

/// Default third pole of every axis (1/s): the middle of the paper's pair
/// (−2, −3). Every mode stays in the paper's band [−3, −2]: the integrator
/// adds no faster mode (gains, and the noise they pass, of the paper's
/// size) and no slower one (a constant disturbance decays as fast as the
/// paper's own transients, within the 5 s a step leaves before
/// metrics.steady_from in doc/model.md's check). Slower integral poles (−1,
/// −0.5) leave millimetres of the push's integral after 5 s.
inline constexpr double kDefaultIntegralPole = -2.5;

/// Smallest relative distance |λ₃ − λ_i| / |λ_i| between the integral pole
/// and each pole of controller.poles. A closer pair is a double root of the
/// axis' cubic: the closed loop is then defective (a Jordan block per axis)
/// and its computed eigenvalues, like those of the real plant under any
/// model error, move by the square root of a perturbation rather than in
/// proportion. At 1 % apart the eigenvalues of the design still come out
/// within 1e-8 of the request (test IntegralAction.EigenvaluesAtTheSeparationBound).
inline constexpr double kMinIntegralPoleSeparation = 1e-2;

/// Throws InvalidParameter("controller.integral_pole", …) unless
/// integral_pole is finite, strictly negative (1/s) and at least
/// kMinIntegralPoleSeparation·|λ_i| away from both poles (λ₁, λ₂) of
/// controller.poles; the message shows the offending value.
void ValidateIntegralPole(const std::array<double, 2>& poles, double integral_pole);

/// The design model linearised at home with the integrator states:
/// z = [δχ; ξ] (18), ż = A z + D δu with
///   A = [A₁₂ 0; −S 0],  D = [D₁₂; 0],  S = [I₆ 0] (ξ̇ = q_ref − q = −δq).
/// ξ is in m·s (positions) and rad·s (angles).
struct IntegralPlant {
  Matrix18d A;
  Matrix18x6d D;
};

/// Builds IntegralPlant from the 12-state linearisation (A 12×12, D 12×6).
/// Does not throw.
IntegralPlant AugmentWithIntegrator(const PlantJacobians& plant);

/// The state feedback with integral action, δu = K δχ + K_integral ξ.
struct IntegralDesign {
  IntegralPlant plant;
  /// The pole placement with indices 3: eig = λ₁, λ₂, λ₃, six times each.
  /// Always computed: it is the LQI's stabilising start.
  PolePlacementOf<3> placement;
  std::optional<LqrDesignOf<18>> lqi;  // controller.kind: lqr
  Mat<double, 6, 12> K;                // the gain in use on δχ (N/m, N/rad, N·s/m, N·s/rad)
  Matrix6d K_integral;                 // the gain in use on ξ (N/(m·s), N/(rad·s))
  Matrix18d closed_loop_A;             // A + D [K, K_integral] (1/s and the units of A)
  Eigen::Matrix<std::complex<double>, 18, 1> closed_loop_eigenvalues;  // of closed_loop_A, 1/s
};

/// Pole placement of the augmented plant with poles (λ₁, λ₂, integral_pole)
/// on every axis and, when `lqi_weights` is non-null, the LQI: K = −R⁻¹ Dᵀ P
/// for Q = diag(state_weights, integral_weights), R = diag(input_weights),
/// by Newton–Kleinman started from the pole-placement gain. Throws
/// InvalidParameter for bad poles (ValidatePoles, ValidateIntegralPole) and
/// std::runtime_error when the augmented pair is not controllable with
/// indices 3 or the LQI fails DesignLqi's checks.
IntegralDesign DesignIntegralAction(const PlantJacobians& plant, const std::array<double, 2>& poles,
                                    double integral_pole, const LqrWeights* lqi_weights);

/// One sample of the discretised integrator (forward Euler at the sample
/// period): ξ_{k+1} = ξ_k + dt·pose_error with pose_error = q_ref,k − q̂_k
/// (positions in m, angles in rad, as differences like the rest of the law),
/// unless anti_windup and the increment would drive a saturated leg further:
/// a leg j with |u_command,j| > u_limit and sign(u_command,j)·(K_integral
/// dt·pose_error)_j > 0 holds ξ (conditional integration). u_command (N) is
/// the law's output before the clipping, u_limit (N, may be +∞) the force
/// limit, dt (s) the sample period. Sets *held (when non-null) to whether ξ
/// was held. Does not throw.
Vector6d NextIntegratorState(const Vector6d& xi, const Vector6d& pose_error,
                             const Matrix6d& K_integral, const Vector6d& u_command, double u_limit,
                             double dt, bool anti_windup, bool* held = nullptr);

}  // namespace stewart
