// Force profiles beyond the paper's single step (doc/model.md "Force
// profiles, initial state, reference trajectories"): a list of events with
// linear ramps, an oscillation added while the force is on, or a measured
// force history read from a CSV file. Each becomes an ExternalLoad, with
// every switching time and ramp corner listed as a discontinuity so that
// the plant re-initialises CVODE there.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "stewart/model/types.h"
#include "stewart/sim/external_load.h"

namespace stewart {

/// First sample index k with t_k = k·dt ≥ time (times within 1e-6 of a
/// sample snap to it, so on = 2.0 with dt = 1e-3 gives k = 2000);
/// LONG_MAX for time = +∞.
long FirstSampleAtOrAfter(double time, double dt);

/// amplitude·sin(2π·frequency·t + phase) (N, W), t the absolute time (s),
/// added to the force vector while an event is on. Zero amplitude: none.
struct ForceOscillation {
  Vector3d amplitude = Vector3d::Zero();  // N
  double frequency = 1.0;                 // Hz
  double phase = 0.0;                     // rad
  bool active() const { return amplitude.squaredNorm() > 0; }
  Vector3d At(double t) const;
};

/// One push: `vector` (N, W) on over [on, off) (switched by sample index),
/// with linear rise and fall of `ramp` s inside that interval.
struct ForceEvent {
  Vector3d vector = Vector3d::Zero();
  double on = 0;                                           // s
  double off = std::numeric_limits<double>::infinity();    // s; ∞: until the end
  bool has_point = false;                                  // false: the point is force.point's path
  Vector3d point = Vector3d::Zero();                       // m (has_point)
  double ramp = std::numeric_limits<double>::quiet_NaN();  // s; NaN: force.ramp
};

/// A force history: f and r at knots t (strictly increasing), linearly
/// interpolated; f is zero outside [t.front(), t.back()], r holds the nearest
/// end knot's value there.
struct ForceTable {
  std::vector<double> t;
  std::vector<Vector3d> f, r;
  Vector3d ForceAt(double time) const;
  Vector3d PointAt(double time) const;
};

/// The load of `events` (validated: in time order, not overlapping), each
/// switched on at its first sample at or after `on` and off likewise: the
/// force is env(t)·(vector + oscillation(t)) with env rising linearly from 0
/// to 1 over ramp s after the switch-on and falling back to 0 over the ramp
/// s before the switch-off. The point is the event's own, else
/// `default_point(t)`; between events it is the latest event's (the first
/// event's before it). `default_ramp` stands for an event's NaN ramp.
ExternalLoad MakeEventsLoad(const std::vector<ForceEvent>& events, double default_ramp,
                            const ForceOscillation& oscillation,
                            const std::function<Vector3d(double)>& default_point, double dt);

/// The load of a force history (every knot listed as a discontinuity).
ExternalLoad MakeTableLoad(std::shared_ptr<const ForceTable> table);

/// Throws InvalidParameter naming the field ("force.events.1.on", "force.ramp",
/// "force.oscillation.frequency", …) of the first invalid value: a
/// non-finite vector or point, a negative or non-finite ramp, a ramp longer
/// than half its event, an event not after the previous one's off, off not
/// after on, an oscillation with a non-positive frequency.
void ValidateForceEvents(const std::vector<ForceEvent>& events, double default_ramp,
                         const ForceOscillation& oscillation);

}  // namespace stewart
