#include "stewart/sim/scenario.h"

#include <utility>

#include <cmath>
#include <stdexcept>

#include "stewart/common/math_constants.h"
#include "stewart/common/number_format.h"
#include "stewart/sim/validity_monitor.h"

namespace stewart {
namespace {

void RequirePositive(const char* field, double v) {
  if (!std::isfinite(v) || !(v > 0)) {
    throw InvalidParameter(field, "must be a positive finite number, got " + FormatNumber(v, 6));
  }
}

// A positive number, or +infinity for "none".
void RequirePositiveOrNone(const char* field, double v) {
  if (!(v > 0)) {
    throw InvalidParameter(
        field, "must be a positive number (or null / .inf: none), got " + FormatNumber(v, 6));
  }
}

}  // namespace

Vector3d ForcePointPath::At(double t) const {
  if (kind == Kind::kFixed) return position;
  const double phi = phase + 2 * kPi * t / period;
  return Vector3d(radius * std::cos(phi), radius * std::sin(phi), 0.0);
}

long ForceProfile::OnSample(double dt) const { return FirstSampleAtOrAfter(on, dt); }
long ForceProfile::OffSample(double dt) const { return FirstSampleAtOrAfter(off, dt); }

ExternalLoad ForceProfile::MakeLoad(double dt) const {
  if (profile) return MakeTableLoad(profile);
  if (!events.empty() || ramp > 0 || oscillation.active()) {
    std::vector<ForceEvent> list = events;
    if (list.empty()) list.push_back(ForceEvent{vector, on, off, false, Vector3d::Zero(), ramp});
    const ForcePointPath path = point;
    return MakeEventsLoad(
        list, ramp, oscillation, [path](double t) { return path.At(t); }, dt);
  }
  // The paper's single step, exactly as it always was.
  const long k_on = OnSample(dt), k_off = OffSample(dt);
  // The same products k·dt as the closed loop's sample times, so that the
  // switch falls exactly on a sample boundary.
  const double t_on = static_cast<double>(k_on) * dt;
  const double t_off = k_off == std::numeric_limits<long>::max()
                           ? std::numeric_limits<double>::infinity()
                           : static_cast<double>(k_off) * dt;
  ExternalLoad load;
  const Vector3d f = vector;
  load.force = [f, t_on, t_off](double t) -> Vector3d {
    return (t >= t_on && t < t_off) ? f : Vector3d::Zero();
  };
  const ForcePointPath path = point;
  load.point = [path](double t) -> Vector3d { return path.At(t); };
  load.discontinuities.push_back(t_on);
  if (std::isfinite(t_off)) load.discontinuities.push_back(t_off);
  return load;
}

void ValidateDesignPlatform(const PlatformParameters& design) {
  try {
    const PlatformModel model(design);
  } catch (const InvalidParameter& e) {
    std::string field = e.field();
    if (field.rfind("platform", 0) == 0) field.replace(0, 8, "design");
    std::string message = e.what();
    const std::string prefix = e.field() + ": ";
    if (message.rfind(prefix, 0) == 0) message = message.substr(prefix.size());
    throw InvalidParameter(field, message);
  }
}

namespace {

// The actuator, the force and its point of application, in the order
// ScenarioConfig::Validate reports them.
void ValidateActuator(const ActuatorLimits& actuator) {
  if (std::isnan(actuator.force_limit) || !(actuator.force_limit > 0)) {
    throw InvalidParameter("actuator.force_limit", "must be positive (or .inf: no limit), got " +
                                                       FormatNumber(actuator.force_limit, 6));
  }
  if (!std::isfinite(actuator.stroke_min) || actuator.stroke_min < 0) {
    throw InvalidParameter("actuator.stroke_min",
                           "must be finite and >= 0, got " + FormatNumber(actuator.stroke_min, 6));
  }
  if (std::isnan(actuator.stroke_max) || !(actuator.stroke_max > actuator.stroke_min)) {
    throw InvalidParameter(
        "actuator.stroke_max",
        "must exceed actuator.stroke_min = " + FormatNumber(actuator.stroke_min, 6) + ", got " +
            FormatNumber(actuator.stroke_max, 6));
  }
  if (!std::isfinite(actuator.time_constant) || actuator.time_constant < 0) {
    throw InvalidParameter("actuator.time_constant", "must be finite and >= 0 (0: ideal), got " +
                                                         FormatNumber(actuator.time_constant, 6));
  }
}

void ValidateForce(const ForceProfile& force) {
  if (!force.vector.allFinite()) throw InvalidParameter("force.vector", "must be finite");
  if (!std::isfinite(force.on) || force.on < 0) {
    throw InvalidParameter("force.on", "must be finite and >= 0, got " + FormatNumber(force.on, 6));
  }
  if (std::isnan(force.off) || !(force.on < force.off)) {
    throw InvalidParameter("force.off",
                           "must be later than force.on = " + FormatNumber(force.on, 6) + ", got " +
                               FormatNumber(force.off, 6));
  }
  ValidateForceEvents(force.events, force.ramp, force.oscillation);
  if (force.events.empty() && 2 * force.ramp > force.off - force.on) {
    throw InvalidParameter("force.ramp", "rise and fall of " + FormatNumber(force.ramp, 6) +
                                             " s do not fit between force.on and force.off");
  }
  if (!force.profile_file.empty() && !force.profile) {
    throw InvalidParameter("force.profile", "the file has not been read");
  }
}

void ValidateForcePoint(const ForcePointPath& point) {
  if (point.kind == ForcePointPath::Kind::kFixed) {
    if (!point.position.allFinite()) {
      throw InvalidParameter("force.point.position", "must be finite");
    }
  } else {
    RequirePositive("force.point.radius", point.radius);
    RequirePositive("force.point.period", point.period);
    if (!std::isfinite(point.phase)) {
      throw InvalidParameter("force.point.phase", "must be finite");
    }
  }
}

}  // namespace

void ScenarioConfig::Validate() const {
  platform.Validate();
  if (design) ValidateDesignPlatform(*design);
  plant.Validate();
  controller.Validate();
  estimator.Validate();
  if (estimator.bias.process_std > 0 && estimator.kind != EstimatorOptions::Kind::kMhEkf) {
    throw InvalidParameter("estimator.bias.process_std",
                           "a bias force is estimated by estimator.kind: mh-ekf only (one filter "
                           "cannot tell a bias from a push it has not seen start), got " +
                               FormatNumber(estimator.bias.process_std, 6));
  }
  sensors.Validate();
  if (const double d = estimator.believed.delay; d >= duration / sample_period) {
    throw InvalidParameter("estimator.sensors.delay",
                           "a believed delay of " + FormatNumber(d, 6) +
                               " samples is not shorter than the "
                               "run (" +
                               FormatNumber(duration / sample_period, 6) + " sample periods)");
  }
  RequirePositive("duration", duration);
  RequirePositive("sample_period", sample_period);
  if (estimator.kind == EstimatorOptions::Kind::kMhEkf) {  // per-sample switch probabilities
    for (const auto& [field, rate] :
         {std::pair<const char*, double>{"estimator.mh.onset_rate", estimator.mh.onset_rate},
          {"estimator.mh.release_rate", estimator.mh.release_rate}}) {
      if (rate * sample_period > 1) {
        throw InvalidParameter(field,
                               "times sample_period must be <= 1, got " + FormatNumber(rate, 6));
      }
    }
  }
  if (sample_period > duration) {
    throw InvalidParameter("sample_period", "must not exceed the duration " +
                                                FormatNumber(duration, 6) + ", got " +
                                                FormatNumber(sample_period, 6));
  }
  if (!std::isfinite(steady_from) || steady_from < 0) {
    throw InvalidParameter("metrics.steady_from",
                           "must be finite and >= 0, got " + FormatNumber(steady_from, 6));
  }
  ValidateActuator(actuator);
  RequirePositiveOrNone("monitor.nis_limit", monitor.nis_limit);
  RequirePositive("monitor.nis_window", monitor.nis_window);
  RequirePositiveOrNone("monitor.divergence_innovation", monitor.divergence_innovation);
  if (!std::isnan(monitor.divergence_force)) {
    RequirePositiveOrNone("monitor.divergence_force", monitor.divergence_force);
  }
  RequirePositive("monitor.divergence_window", monitor.divergence_window);
  if (!std::isfinite(monitor.min_leg_length) || monitor.min_leg_length < 0) {
    throw InvalidParameter("monitor.min_leg_length", "must be finite and >= 0, got " +
                                                         FormatNumber(monitor.min_leg_length, 6));
  }
  ValidateValidityMonitor(monitor);
  ValidateForce(force);
  if (!initial.pose.array().isNaN().all() && !initial.pose.allFinite()) {
    throw InvalidParameter("initial.pose", "must be finite (or null: home)");
  }
  if (!initial.twist.allFinite()) throw InvalidParameter("initial.twist", "must be finite");
  reference.Validate();
  ValidateForcePoint(force.point);
}

std::vector<std::string> PaperScenarioNames() {
  return {"step-without-feedforward", "step-with-feedforward", "circle", "circle-noisy"};
}

ScenarioConfig PaperScenario(const std::string& name) {
  ScenarioConfig c;  // the defaults are the reference platform and the step force
  if (name == "step-without-feedforward") {
    c.controller.feedforward = false;
  } else if (name == "step-with-feedforward") {
    c.controller.feedforward = true;
  } else if (name == "circle" || name == "circle-noisy") {
    c.duration = 10.0;
    c.force.on = 1.0;
    c.force.off = std::numeric_limits<double>::infinity();
    c.force.point.kind = ForcePointPath::Kind::kCircle;
    c.force.point.radius = 0.4;
    c.force.point.period = 2.0;
    if (name == "circle-noisy") c.sensors.point_std = 0.05;  // truth and filter
  } else {
    throw std::invalid_argument("unknown paper scenario '" + name + "'");
  }
  return c;
}

}  // namespace stewart
