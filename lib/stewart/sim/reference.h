// Reference trajectories the controller tracks (doc/model.md "Force
// profiles, initial state, reference trajectories"): χ_ref(t) = [q_ref;
// q̇_ref] with q̇_ref the twist (ṫ_ref, ω_ref = E(θ_ref) θ̇_ref), and the
// acceleration (ẗ_ref, ω̇_ref) the reference feedforward needs.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "stewart/model/types.h"

namespace stewart {

/// A pose history: poses q (t, θ) at knots t (strictly increasing).
struct PoseTable {
  std::vector<double> t;
  std::vector<Vector6d> q;
};

/// User-facing reference settings.
struct ReferenceOptions {
  /// kHold: the home pose at rest (the paper). kSinusoid: q_ref = home +
  /// amplitude ∘ sin(2π·frequency·t + phase), per pose axis. kProfile: the
  /// poses of a CSV file, a cubic Hermite interpolation with continuous
  /// velocity, holding the first/last pose outside the table.
  enum class Path { kHold, kSinusoid, kProfile };
  Path path = Path::kHold;
  Vector6d amplitude = Vector6d::Zero();     // m, m, m, rad, rad, rad (kSinusoid)
  Vector6d phase = Vector6d::Zero();         // rad (kSinusoid)
  double frequency = 0.5;                    // Hz (kSinusoid)
  std::string profile_file;                  // the CSV as given in the spec (kProfile)
  std::shared_ptr<const PoseTable> profile;  // its contents (kProfile)

  /// Throws InvalidParameter ("reference.amplitude", "reference.frequency",
  /// "reference.phase", "reference.profile") for non-finite values, a
  /// non-positive frequency, or a profile path without its table.
  void Validate() const;
};

/// The reference at one time.
struct ReferencePoint {
  Vector6d q = Vector6d::Zero();             // pose [t; θ] (m, rad)
  Vector6d twist = Vector6d::Zero();         // [ṫ; ω] (m/s, rad/s, ω in W)
  Vector6d acceleration = Vector6d::Zero();  // [ẗ; ω̇] (m/s², rad/s²)
  /// χ_ref = [q; twist] (12).
  Vector12d Chi() const;
};

/// Evaluates ReferenceOptions about a home pose.
class ReferenceTrajectory {
 public:
  /// `options` validated first (throws InvalidParameter).
  ReferenceTrajectory(const ReferenceOptions& options, const Vector6d& home);
  ReferencePoint At(double t) const;
  bool holds() const { return options_.path == ReferenceOptions::Path::kHold; }

 private:
  ReferenceOptions options_;
  Vector6d home_;
  std::vector<Vector6d> tangents_;  // kProfile: dq/dt at the knots
};

/// From a pose and its first two time derivatives (dq/dt, d²q/dt² with the
/// angle rates θ̇, θ̈): the twist [ṫ; E(θ)θ̇] and [ẗ; E(θ)θ̈ + Ė(θ, θ̇)θ̇].
ReferencePoint ReferenceFromPoseDerivatives(const Vector6d& q, const Vector6d& q_dot,
                                            const Vector6d& q_ddot);

}  // namespace stewart
