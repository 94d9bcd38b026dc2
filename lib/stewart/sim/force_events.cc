#include "stewart/sim/force_events.h"

#include <algorithm>
#include <cmath>

#include "stewart/common/math_constants.h"
#include "stewart/common/number_format.h"
#include "stewart/model/platform_model.h"

namespace stewart {
namespace {

// Switching times within this fraction of a sample of a boundary snap to it,
// so that on = 2.0 with dt = 1e-3 switches at k = 2000 despite rounding.
constexpr double kSnap = 1e-6;

double SampleTime(long k, double dt) {
  return k == std::numeric_limits<long>::max() ? std::numeric_limits<double>::infinity()
                                               : static_cast<double>(k) * dt;
}

// An event with its switching times on the sample grid.
struct Switched {
  double t_on, t_off, ramp;
  Vector3d vector;
  bool has_point;
  Vector3d point;
  double Envelope(double t) const {
    if (!(t >= t_on && t < t_off)) return 0.0;
    if (ramp <= 0) return 1.0;
    return std::min({1.0, (t - t_on) / ramp, (t_off - t) / ramp});
  }
};

// Index of the last knot ≤ time, clamped to [0, n − 2].
std::size_t Segment(const std::vector<double>& t, double time) {
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  const std::size_t i = it == t.begin() ? 0 : static_cast<std::size_t>(it - t.begin()) - 1;
  return std::min(i, t.size() - 2);
}

Vector3d Lerp(const std::vector<double>& t, const std::vector<Vector3d>& v, double time) {
  if (time <= t.front()) return v.front();
  if (time >= t.back()) return v.back();
  const std::size_t i = Segment(t, time);
  const double s = (time - t[i]) / (t[i + 1] - t[i]);
  return v[i] + s * (v[i + 1] - v[i]);
}

}  // namespace

long FirstSampleAtOrAfter(double time, double dt) {
  if (std::isinf(time)) return std::numeric_limits<long>::max();
  return static_cast<long>(std::ceil(time / dt - kSnap));
}

Vector3d ForceOscillation::At(double t) const {
  return amplitude * std::sin(2 * kPi * frequency * t + phase);
}

Vector3d ForceTable::ForceAt(double time) const {
  if (t.size() < 2 || time < t.front() || time > t.back()) return Vector3d::Zero();
  return Lerp(t, f, time);
}

Vector3d ForceTable::PointAt(double time) const {
  if (t.size() < 2) return Vector3d::Zero();
  return Lerp(t, r, time);
}

ExternalLoad MakeEventsLoad(const std::vector<ForceEvent>& events, double default_ramp,
                            const ForceOscillation& oscillation,
                            const std::function<Vector3d(double)>& default_point, double dt) {
  std::vector<Switched> switched;
  ExternalLoad load;
  for (const ForceEvent& e : events) {
    Switched s{SampleTime(FirstSampleAtOrAfter(e.on, dt), dt),
               SampleTime(FirstSampleAtOrAfter(e.off, dt), dt),
               std::isnan(e.ramp) ? default_ramp : e.ramp,
               e.vector,
               e.has_point,
               e.point};
    switched.push_back(s);
    for (double d : {s.t_on, s.t_on + s.ramp, s.t_off - s.ramp, s.t_off}) {
      if (std::isfinite(d)) load.discontinuities.push_back(d);
    }
  }
  std::sort(load.discontinuities.begin(), load.discontinuities.end());
  load.discontinuities.erase(std::unique(load.discontinuities.begin(), load.discontinuities.end()),
                             load.discontinuities.end());
  // The event whose switch-on is the latest at or before t (the first before any).
  auto latest = [switched](double t) -> std::size_t {
    std::size_t i = 0;
    while (i + 1 < switched.size() && switched[i + 1].t_on <= t) ++i;
    return i;
  };
  const ForceOscillation osc = oscillation;
  load.force = [switched, latest, osc](double t) -> Vector3d {
    if (switched.empty()) return Vector3d::Zero();
    const Switched& s = switched[latest(t)];
    const double env = s.Envelope(t);
    if (env == 0.0) return Vector3d::Zero();
    const Vector3d f = osc.active() ? Vector3d(s.vector + osc.At(t)) : s.vector;
    return env == 1.0 ? f : Vector3d(env * f);
  };
  const std::function<Vector3d(double)> fallback = default_point;
  load.point = [switched, latest, fallback](double t) -> Vector3d {
    if (switched.empty()) return fallback(t);
    const Switched& s = switched[latest(t)];
    return s.has_point ? s.point : fallback(t);
  };
  return load;
}

ExternalLoad MakeTableLoad(std::shared_ptr<const ForceTable> table) {
  ExternalLoad load;
  load.discontinuities = table->t;  // corners of the interpolation, jumps at the ends
  load.force = [table](double t) { return table->ForceAt(t); };
  load.point = [table](double t) { return table->PointAt(t); };
  return load;
}

void ValidateForceEvents(const std::vector<ForceEvent>& events, double default_ramp,
                         const ForceOscillation& oscillation) {
  if (!std::isfinite(default_ramp) || default_ramp < 0) {
    throw InvalidParameter("force.ramp",
                           "must be finite and >= 0, got " + FormatNumber(default_ramp, 6));
  }
  if (!oscillation.amplitude.allFinite()) {
    throw InvalidParameter("force.oscillation.amplitude", "must be finite");
  }
  if (oscillation.active() &&
      (!std::isfinite(oscillation.frequency) || !(oscillation.frequency > 0))) {
    throw InvalidParameter(
        "force.oscillation.frequency",
        "must be a positive finite number, got " + FormatNumber(oscillation.frequency, 6));
  }
  if (!std::isfinite(oscillation.phase)) {
    throw InvalidParameter("force.oscillation.phase", "must be finite");
  }
  for (std::size_t i = 0; i < events.size(); ++i) {
    const ForceEvent& e = events[i];
    const std::string key = "force.events." + std::to_string(i) + ".";
    if (!e.vector.allFinite()) throw InvalidParameter(key + "vector", "must be finite");
    if (e.has_point && !e.point.allFinite())
      throw InvalidParameter(key + "point", "must be finite");
    if (!std::isfinite(e.on) || e.on < 0) {
      throw InvalidParameter(key + "on", "must be finite and >= 0, got " + FormatNumber(e.on, 6));
    }
    if (i > 0 && e.on < events[i - 1].off) {
      throw InvalidParameter(key + "on", "event " + std::to_string(i) + " starts at " +
                                             FormatNumber(e.on, 6) + " s, before event " +
                                             std::to_string(i - 1) +
                                             " ends (off = " + FormatNumber(events[i - 1].off, 6) +
                                             " s): events must be in time order, not overlapping");
    }
    if (std::isnan(e.off) || !(e.off > e.on)) {
      throw InvalidParameter(key + "off", "must be later than on = " + FormatNumber(e.on, 6) +
                                              ", got " + FormatNumber(e.off, 6));
    }
    const double ramp = std::isnan(e.ramp) ? default_ramp : e.ramp;
    if (!std::isfinite(ramp) || ramp < 0) {
      throw InvalidParameter(key + "ramp", "must be finite and >= 0, got " + FormatNumber(ramp, 6));
    }
    if (2 * ramp > e.off - e.on) {
      throw InvalidParameter(std::isnan(e.ramp) ? "force.ramp" : key + "ramp",
                             "rise and fall of " + FormatNumber(ramp, 6) +
                                 " s do not fit in event " + std::to_string(i) + " (" +
                                 FormatNumber(e.off - e.on, 6) + " s long)");
    }
  }
}

}  // namespace stewart
