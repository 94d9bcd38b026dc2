// The external disturbance on the platform as a function of time: a force and
// its point of application (doc/model.md, "Frames, state and units"). The plant
// integrates through it; the discontinuity list tells the integrator where to
// restart so that it never has to step across a jump.
#pragma once

#include <functional>
#include <vector>

#include "stewart/model/types.h"

namespace stewart {

/// An external force f(t) applied at the point r(t) of the platform.
struct ExternalLoad {
  /// f(t): force (N), in W. Piecewise continuous, right-continuous at its
  /// jumps (at a listed discontinuity d, force(d) is the value after the jump).
  std::function<Vector3d(double t)> force;
  /// r(t): point of application (m), measured from the platform origin along
  /// the W axes. Continuous, except possibly at the listed discontinuities.
  std::function<Vector3d(double t)> point;
  /// Sorted (ascending) times (s) where force or point jumps. The plant
  /// restarts its integrator at each of them.
  std::vector<double> discontinuities;

  /// No load: zero force at the platform origin, no discontinuities.
  static ExternalLoad None() {
    return ExternalLoad{[](double) -> Vector3d { return Vector3d::Zero(); },
                        [](double) -> Vector3d { return Vector3d::Zero(); },
                        {}};
  }
};

}  // namespace stewart
