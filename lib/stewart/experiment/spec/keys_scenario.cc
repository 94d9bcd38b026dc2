// The keys of force profiles, the initial state and the reference (doc/model.md
// "Force profiles, initial state, reference trajectories"), the actuator, the
// monitors, the metrics and the output (key_groups.h).
#include "stewart/experiment/spec/key_groups.h"

#include <limits>

namespace stewart::spec_detail {
namespace {

template <double ActuatorLimits::*kField>
double* Actuator(Resolved& r) {
  return &(r.config.actuator.*kField);
}

template <double FailureMonitor::*kField>
double* Monitor(Resolved& r) {
  return &(r.config.monitor.*kField);
}

}  // namespace

void AddForceKeys(Keys& t) {
  t.push_back(Reals("force.vector", 3, "N", "external force, base-frame axes",
                    [](Resolved& r) { return r.config.force.vector.data(); }));
  t.push_back(Real("force.on", "s", "time the force switches on",
                   [](Resolved& r) { return &r.config.force.on; }));
  t.push_back(RealOrNone("force.off", "s", "time the force switches off; null or .inf: never",
                         [](Resolved& r) { return &r.config.force.off; }));
  t.push_back(Choice(
      kPointPathKey,
      "path of the point of application: fixed (position) or circle (radius, period, phase)",
      {"fixed", "circle"},  // in the order of ForcePointPath::Kind
      [](const Resolved& r) { return static_cast<int>(r.config.force.point.kind); },
      [](Resolved& r, int v) {
        r.config.force.point.kind = static_cast<ForcePointPath::Kind>(v);
      }));
  t.push_back(
      OnPointPath(PointPath::kFixed,
                  Reals("force.point.position", 3, "m",
                        "(fixed) point of application from the platform origin, base-frame axes",
                        [](Resolved& r) { return r.config.force.point.position.data(); })));
  t.push_back(OnPointPath(
      PointPath::kCircle,
      Real("force.point.radius", "m", "(circle) radius of r(t) = radius (cos φ, sin φ, 0)",
           [](Resolved& r) { return &r.config.force.point.radius; })));
  t.push_back(OnPointPath(
      PointPath::kCircle,
      Real("force.point.period", "s", "(circle) time of one counter-clockwise turn, seen from +z",
           [](Resolved& r) { return &r.config.force.point.period; })));
  t.push_back(OnPointPath(PointPath::kCircle,
                          Real("force.point.phase", "rad", "(circle) angle φ at t = 0",
                               [](Resolved& r) { return &r.config.force.point.phase; })));
}

void AddForceProfileKeys(Keys& t) {
  t.push_back(Real("force.ramp", "s",
                   "rise and fall time of the force (and of each event without its own ramp); "
                   "0: a step",
                   [](Resolved& r) { return &r.config.force.ramp; }));
  t.push_back(Reals("force.oscillation.amplitude", 3, "N",
                    "amplitude of amplitude·sin(2π·frequency·t + phase), added to the force "
                    "vector while it is on; zero: none",
                    [](Resolved& r) { return r.config.force.oscillation.amplitude.data(); }));
  t.push_back(Real("force.oscillation.frequency", "Hz", "frequency of the oscillation",
                   [](Resolved& r) { return &r.config.force.oscillation.frequency; }));
  t.push_back(Real("force.oscillation.phase", "rad", "phase of the oscillation at t = 0",
                   [](Resolved& r) { return &r.config.force.oscillation.phase; }));
  t.push_back(Key("force.events", Kind::kEvents, "N, s, m",
                  "list of pushes {vector, on, off (null: never), point (fixed; default "
                  "force.point), ramp (default force.ramp)} in time order, not overlapping; "
                  "replaces force.vector, on and off"));
  t.push_back(File("force.profile",
                   "CSV file t,fx,fy,fz,rx,ry,rz (s, N, m; path relative to the spec): the force "
                   "and point, linearly interpolated, zero force outside its times; replaces the "
                   "step and events; null: none",
                   [](Resolved& r) { return &r.config.force.profile_file; }));
}

void AddInitialKeys(Keys& t) {
  KeySpec pose = Reals("initial.pose", 6, "m, rad",
                       "initial true pose [x, y, z, θx, θy, θz]; null: platform.home",
                       [](Resolved& r) { return r.config.initial.pose.data(); });
  pose.nullable = true;
  t.push_back(pose);
  t.push_back(Reals("initial.twist", 6, "m/s, rad/s", "initial true twist [ṫ, ω]",
                    [](Resolved& r) { return r.config.initial.twist.data(); }));
  t.push_back(Bool("initial.filter_from_truth",
                   "start the filter from the true initial state instead of its prior (home at "
                   "rest)",
                   [](Resolved& r) { return &r.config.initial.filter_from_truth; }));
}

void AddReferenceKeys(Keys& t) {
  t.push_back(Choice(
      "reference.path",
      "pose the controller tracks: hold (home), sinusoid (amplitude, phase, frequency) or "
      "profile (reference.profile)",
      {"hold", "sinusoid", "profile"},  // in the order of ReferenceOptions::Path
      [](const Resolved& r) { return static_cast<int>(r.config.reference.path); },
      [](Resolved& r, int v) {
        r.config.reference.path = static_cast<ReferenceOptions::Path>(v);
      }));
  t.push_back(Reals("reference.amplitude", 6, "m, rad",
                    "(sinusoid) amplitude per pose axis of home + amplitude·sin(2π·frequency·t + "
                    "phase)",
                    [](Resolved& r) { return r.config.reference.amplitude.data(); }));
  t.push_back(Reals("reference.phase", 6, "rad", "(sinusoid) phase per pose axis",
                    [](Resolved& r) { return r.config.reference.phase.data(); }));
  t.push_back(Real("reference.frequency", "Hz", "(sinusoid) frequency",
                   [](Resolved& r) { return &r.config.reference.frequency; }));
  t.push_back(File("reference.profile",
                   "(profile) CSV file t,x,y,z,theta_x,theta_y,theta_z (s, m, rad; path relative "
                   "to the spec): cubic Hermite, continuous velocity, the end poses held outside",
                   [](Resolved& r) { return &r.config.reference.profile_file; }));
}

void AddActuatorKeys(Keys& t) {
  using A = ActuatorLimits;
  AddNumbers(t, "actuator.",
             {{"force_limit", "N", Actuator<&A::force_limit>,
               "leg force limit |u_i|: commands beyond it are clipped and counted "
               "(metrics/saturated_samples); null or .inf: none",
               /*null_is_none=*/true},
              {"stroke_min", "m", Actuator<&A::stroke_min>,
               "shortest leg length of the stroke range; a shorter leg stops the run"},
              {"stroke_max", "m", Actuator<&A::stroke_max>,
               "longest leg length of the stroke range; a longer leg stops the run; null or "
               ".inf: none",
               /*null_is_none=*/true},
              {"time_constant", "s", Actuator<&A::time_constant>,
               "first-order lag τ u̇ = u_cmd − u of each leg force, u(0) = u₀; 0: ideal (the filter "
               "believes estimator.actuator.time_constant, by default this)"}});
}

void AddMonitorKeys(Keys& t) {
  using M = FailureMonitor;
  AddNumbers(
      t, "monitor.",
      {{"nis_limit", "1", Monitor<&M::nis_limit>,
        "NIS above which, for nis_window, the run stops (an inconsistency made fatal); null or "
        ".inf (the default): off, inconsistency is reported by mean_nis and nis_above_999",
        /*null_is_none=*/true},
       {"nis_window", "s", Monitor<&M::nis_window>,
        "how long the NIS must stay above nis_limit to stop the run"},
       {"divergence_innovation", "m", Monitor<&M::divergence_innovation>,
        "the filter has diverged when its prediction misses a measured leg length by more than "
        "this for divergence_window; null or .inf: off",
        /*null_is_none=*/true},
       {"divergence_window", "s", Monitor<&M::divergence_window>,
        "how long an estimate must stay beyond a divergence bound to stop the run"},
       {"min_leg_length", "m", Monitor<&M::min_leg_length>,
        "a true leg shorter than this is a degenerate pose and stops the run"},
       {"angle_chart_margin", "rad", Monitor<&M::angle_chart_margin>,
        "the true or estimated θy closer than this to ±π/2 (where the X-Y-Z angles and E(θ) are "
        "singular; cond E(θ) ≈ 2/cos θy, 10 at the default) stops the run; 0: off"},
       {"min_joint_height", "m", Monitor<&M::min_joint_height>,
        "a platform joint (or the platform origin) lower than this above the base plane z = 0 "
        "stops the run; -.inf: off"},
       {"min_conditioning", "1", Monitor<&M::min_conditioning>,
        "σ_min/σ_max of the true B(q) below this (near a singular configuration; the reference "
        "workspace stays above 0.098) stops the run; 0: off"}});
  t.push_back(RealOrNull("monitor.divergence_force", "N",
                         "the filter has diverged when the norm of f̂ stays above this for "
                         "divergence_window; null (the default): 10 × (design mass × gravity + "
                         "the largest force norm); .inf: off",
                         Monitor<&FailureMonitor::divergence_force>,
                         std::numeric_limits<double>::quiet_NaN()));
}

void AddOutputKeys(Keys& t) {
  t.push_back(Real("metrics.steady_from", "s", "start of the window of steady_angle_error",
                   [](Resolved& r) { return &r.config.steady_from; }));
  t.push_back(Int("output.every", "", "keep every Nth sample in the trace (positive integer)",
                  [](Resolved& r) { return &r.output_every; }));
}

}  // namespace stewart::spec_detail
