// The first-order actuator lag τ u̇ = u_cmd − u of every leg force (doc/model.md
// "Design model, sensors, actuators, LQR"). The command is held over each
// sample (zero-order hold), so within [t_k, t_k+1) the force is known in
// closed form,
//   u(t) = u_cmd + (u_k − u_cmd) e^{−(t − t_k)/τ},
// and the plant integrates the exact u(t) instead of carrying u as six extra
// states: the same solution, without touching the plant's 12-state Newton
// system.
#pragma once

#include <cmath>

#include "stewart/model/types.h"

namespace stewart {

/// The leg forces over one sample: u(t) = u_cmd + (u_start − u_cmd)
/// e^{−(t − t_start)/τ}; τ = 0 is the ideal actuator, u(t) = u_cmd.
struct LaggedInput {
  Vector6d u_cmd = Vector6d::Zero();    // N, the held command
  Vector6d u_start = Vector6d::Zero();  // N, the actuator's force at t_start
  double t_start = 0;                   // s
  double time_constant = 0;             // s, τ ≥ 0

  Vector6d At(double t) const {
    if (time_constant == 0) return u_cmd;
    return u_cmd + (u_start - u_cmd) * std::exp(-(t - t_start) / time_constant);
  }
};

/// The actuator's state u (N, six legs) from sample to sample.
class ActuatorLag {
 public:
  /// τ in s (≥ 0), u(0) = u0 (N).
  ActuatorLag(double time_constant, const Vector6d& u0) : tau_(time_constant), u_(u0) {}

  /// The force over [t_k, t_k + Δt) for the command u_cmd held from t_k.
  LaggedInput Hold(const Vector6d& u_cmd, double t_k) const { return {u_cmd, u_, t_k, tau_}; }
  /// u ← u(t_k + Δt) under the held command (s).
  void Advance(const Vector6d& u_cmd, double dt) { u_ = Hold(u_cmd, 0.0).At(dt); }
  /// The actuator's force now (N).
  const Vector6d& output() const { return u_; }
  double time_constant() const { return tau_; }

 private:
  double tau_;
  Vector6d u_;
};

}  // namespace stewart
