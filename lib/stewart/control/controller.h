// The linear state-feedback controller with load feedforward: the pole
// placement of paper eqs 22–28 about the hover point (doc/model.md "Controller").
#pragma once

#include <array>
#include <optional>

#include "stewart/control/integral_action.h"
#include "stewart/control/lqr.h"
#include "stewart/control/pole_placement.h"
#include "stewart/model/linearization.h"
#include "stewart/model/platform_model.h"
#include "stewart/model/types.h"

namespace stewart {

/// User-facing controller settings.
struct ControllerOptions {
  /// kPolePlacement: the paper's pole placement (poles); kLqr: the LQR of
  /// control/lqr.h (lqr weights), started from the pole-placement gain.
  enum class Kind { kPolePlacement, kLqr };
  Kind kind = Kind::kPolePlacement;
  /// Closed-loop poles (λ₁, λ₂) of every axis (1/s): each axis obeys
  /// q̈ − (λ₁+λ₂) q̇ + λ₁λ₂ q = wrench/inertia. The paper uses (−2, −3).
  std::array<double, 2> poles{-2.0, -3.0};
  /// Cancel the estimated external wrench with −B(q̂)⁻¹ [f̂; r̂ × f̂].
  bool feedforward = true;
  /// Q and R of the LQR (kind kLqr only).
  LqrWeights lqr;
  /// Add the reference feedforward u_ref = B(q_ref)⁻¹ w_ref − u₀, the wrench
  /// the reference motion needs on this controller's model
  /// (control/reference_feedforward.h); no effect while the reference holds.
  bool reference_feedforward = false;
  /// Integral action: add ξ̇ = q_ref − q̂ (6 states, ξ(0) = 0) and K_integral ξ
  /// to u (control/integral_action.h, doc/model.md "Integral action").
  bool integral = false;
  /// Third closed-loop pole of every axis with integral action (1/s): the
  /// pole placement makes each axis' polynomial (s − λ₁)(s − λ₂)(s − λ₃).
  double integral_pole = kDefaultIntegralPole;
  /// Conditional integration while a leg saturates (NextIntegratorState);
  /// false lets the integrator wind up, for studies of the scheme.
  bool anti_windup = true;

  /// Throws InvalidParameter("controller.poles", …) unless both poles are
  /// finite and strictly negative, for kLqr for bad weights (see
  /// LqrWeights::Validate, and ValidateIntegralWeights with integral), and
  /// with integral for a bad integral pole (ValidateIntegralPole).
  void Validate() const;
};

/// u = u₀ + K (x̂₁₂ − χ_ref) + K_integral ξ + u_ff, held constant over each
/// sample by the caller (zero-order hold). K places the poles of the plant
/// linearised at home, at rest, under hover forces, with no load (paper eqs
/// 22–28); with integral action [K, K_integral] places those of the plant
/// augmented with ξ. The integrator state ξ (6; m·s, rad·s) is the
/// controller's only state: AdvanceIntegrator moves it once per sample.
class LinearController {
 public:
  /// Validates `options`, linearises the plant at the operating point and
  /// places the poles (with integral action also those of the augmented
  /// plant, or its LQI: DesignIntegralAction). Throws InvalidParameter for
  /// bad options and std::runtime_error if the linearised plant is not
  /// controllable with all controllability indices 2, the augmented one with
  /// indices 3 (see PlacePoles), or an LQR/LQI design fails its checks.
  LinearController(const PlatformModel& model, const ControllerOptions& options);

  /// Leg forces u (6, N) for the filter estimate x̂ = [q; q̇; f; r] (18):
  /// u₀ + K (x̂₁₂ − χ_ref) + u_ff (+ K_integral ξ with integral action),
  /// with u_ff = −B(q̂)⁻¹ [f̂; r̂ × f̂] (B at the
  /// estimated pose, solved by LU) when feedforward is on, else 0. Writes
  /// u_ff to *u_ff when non-null. Throws std::runtime_error if feedforward is
  /// on and B(q̂) is singular (an estimate at a singular pose).
  Vector6d Compute(const Vector18d& x_hat, Vector6d* u_ff = nullptr) const;
  /// The same tracking `chi_ref` (12) instead of the operating point; with
  /// feedforward, a bias force (N, W) at the centre of mass is cancelled
  /// too: u_ff = −B(q̂)⁻¹ [f̂ + b; r̂ × f̂] (Estimator::bias_force).
  Vector6d Compute(const Vector18d& x_hat, const Vector12d& chi_ref, Vector6d* u_ff,
                   const Vector3d& bias_force = Vector3d::Zero()) const;

  /// With integral action, moves ξ one sample on (NextIntegratorState):
  /// `q_ref` and `q_hat` the reference and estimated poses (6; m, rad),
  /// `u_command` the law's u before any clipping (6, N), `u_limit` the
  /// force limit (N, +∞ for none), `dt` the sample period (s). Returns
  /// whether ξ was held against wind-up. Without integral action does
  /// nothing and returns false. Does not throw.
  bool AdvanceIntegrator(const Vector6d& q_ref, const Vector6d& q_hat, const Vector6d& u_command,
                         double u_limit, double dt);
  /// ξ (6; m·s for x, y, z, rad·s for θ): zero without integral action.
  const Vector6d& integrator_state() const { return xi_; }
  /// Sets ξ (e.g. back to 0 for a new run). Does not throw.
  void set_integrator_state(const Vector6d& xi) { xi_ = xi; }

  /// State-feedback gain on δχ (6×12): the pole placement's, the LQR's, or
  /// with integral action its left part.
  const Mat<double, 6, 12>& K() const {
    return integral_ ? integral_->K : lqr_ ? lqr_->K : design_.K;
  }
  /// The gain on ξ (6×6, N/(m·s), N/(rad·s)) with integral action, else empty.
  std::optional<Matrix6d> K_integral() const {
    return integral_ ? std::optional<Matrix6d>(integral_->K_integral) : std::nullopt;
  }
  /// The integral-action design (with integral action), else empty.
  const std::optional<IntegralDesign>& integral() const { return integral_; }
  /// The 12-state LQR design (kind kLqr without integral action), else empty.
  const std::optional<LqrDesign>& lqr() const { return lqr_; }
  /// Hover forces at home (6, N).
  const Vector6d& u0() const { return operating_point_.u0; }
  /// Reference state [q₀; 0] (12).
  const Vector12d& chi_ref() const { return operating_point_.chi0; }
  /// The full pole-placement design (canonical form, closed-loop eigenvalues).
  const PolePlacement& design() const { return design_; }
  const ControllerOptions& options() const { return options_; }
  /// The model the controller is built on (and its reference feedforward).
  const PlatformModel& model() const { return model_; }

 private:
  PlatformModel model_;  // owned copy, so the controller never refers to a dead model
  ControllerOptions options_;
  OperatingPoint operating_point_;
  PolePlacement design_;
  std::optional<LqrDesign> lqr_;
  std::optional<IntegralDesign> integral_;
  Vector6d xi_ = Vector6d::Zero();
};

}  // namespace stewart
