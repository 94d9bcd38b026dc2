// The keys of the estimator and the sensors (key_groups.h).
#include "stewart/experiment/spec/key_groups.h"

#include <limits>
#include <string>
#include <utility>

namespace stewart::spec_detail {
namespace {

template <double NoiseStd::*kField>
double* ProcessStd(Resolved& r) {
  return &(r.config.estimator.process_std.*kField);
}
template <double NoiseStd::*kField>
double* InitialStd(Resolved& r) {
  return &(r.config.estimator.initial_std.*kField);
}

/// One field of NoiseStd: the keys estimator.process_std.NAME and
/// estimator.initial_std.NAME.
struct NoiseStdKey {
  const char* name;
  const char* unit;
  const char* process_of;   // "per-step process-noise std of the …"
  const char* estimate_of;  // "initial std of the … estimate"
  double* (*process)(Resolved&);
  double* (*initial)(Resolved&);
};

template <double NoiseStd::*kField>
NoiseStdKey Noise(const char* name, const char* unit, const char* process_of,
                  const char* estimate_of) {
  return {name, unit, process_of, estimate_of, ProcessStd<kField>, InitialStd<kField>};
}

void AddNoiseStdKeys(Keys& t) {
  const NoiseStdKey fields[] = {
      Noise<&NoiseStd::position>("position", "m", "position", "position"),
      Noise<&NoiseStd::angle>("angle", "rad", "angles", "angle"),
      Noise<&NoiseStd::velocity>("velocity", "m/s", "linear velocity", "linear-velocity"),
      Noise<&NoiseStd::angular_velocity>("angular_velocity", "rad/s", "angular velocity",
                                         "angular-velocity"),
      Noise<&NoiseStd::force>("force", "N", "external force", "force"),
      Noise<&NoiseStd::point>("point", "m", "force point", "force-point"),
  };
  for (const NoiseStdKey& f : fields) {
    t.push_back(Real(std::string("estimator.process_std.") + f.name, f.unit,
                     std::string("per-step process-noise std of the ") + f.process_of, f.process));
  }
  for (const NoiseStdKey& f : fields) {
    KeySpec k = Real(std::string("estimator.initial_std.") + f.name, f.unit,
                     std::string("initial std of the ") + f.estimate_of + " estimate", f.initial);
    if (std::string(f.name) == "point") {
      k.kind = Kind::kRealOrNull;
      k.meaning += "; null: the believed point std (estimator.sensors.point_std)";
      k.null_value = EstimatorOptions{}.initial_std.point;  // the struct's sentinel
      k.reject_negative = true;
    }
    t.push_back(k);
  }
}

using MultipleHypothesis = EstimatorOptions::MultipleHypothesis;

template <double MultipleHypothesis::*kField>
double* Mh(Resolved& r) {
  return &(r.config.estimator.mh.*kField);
}

template <double SensorOptions::*kField>
double* Sensor(Resolved& r) {
  return &(r.config.sensors.*kField);
}

void AddMultipleHypothesisKeys(Keys& t) {
  using MH = MultipleHypothesis;
  AddNumbers(
      t, "estimator.mh.",
      {{"onset_rate", "1/s", Mh<&MH::onset_rate>,
        "(mh-ekf) rate of force onsets: P(no force → force) per sample = rate × sample_period"},
       {"release_rate", "1/s", Mh<&MH::release_rate>,
        "(mh-ekf) rate of force releases: P(force → no force) per sample = rate × "
        "sample_period"},
       {"onset_force_std", "N", Mh<&MH::onset_force_std>,
        "(mh-ekf) std of the force prior when the force hypothesis is seeded from the no-force "
        "one"},
       {"onset_lag", "s", Mh<&MH::onset_lag>,
        "(mh-ekf) how long a seeded force may already have acted: the seed correlates it with "
        "the motion it caused"}});
  using Mixing = MultipleHypothesis::Mixing;
  t.push_back(Choice(
      "estimator.mh.mixing",
      "(mh-ekf) prune (one surviving history per hypothesis, Eriksson & Isaksson 1996) or imm "
      "(textbook IMM moment mixing: noisy steady force, see doc/model.md)",
      {"prune", "imm"},  // in the order of Mixing
      [](const Resolved& r) { return static_cast<int>(r.config.estimator.mh.mixing); },
      [](Resolved& r, int v) { r.config.estimator.mh.mixing = static_cast<Mixing>(v); }));
}

using Beliefs = EstimatorOptions::Beliefs;

template <double Beliefs::*kField>
double* Belief(Resolved& r) {
  return &(r.config.estimator.believed.*kField);
}

void AddBeliefKeys(Keys& t) {
  struct Row {
    const char* key;
    const char* unit;
    double* (*get)(Resolved&);
    const char* meaning;
  };
  const Row rows[] = {
      {"estimator.sensors.leg_length_std", "m", Belief<&Beliefs::leg_length_std>,
       "the leg-length noise std the filter believes; null: sensors.leg_length_std"},
      {"estimator.sensors.point_std", "m", Belief<&Beliefs::point_std>,
       "the force-point noise std the filter believes (and initial_std.point's null); null: "
       "sensors.point_std"},
      {"estimator.sensors.leg_length_resolution", "m", Belief<&Beliefs::leg_length_resolution>,
       "the encoder quantum the filter believes, res²/12 added to each leg's variance; 0: not "
       "told; null: sensors.leg_length_resolution"},
      {"estimator.sensors.delay", "samples", Belief<&Beliefs::delay>,
       "the measurement delay the filter believes (whole samples), compensated by re-predicting "
       "to the current sample; 0: not told; null: sensors.delay"},
      {"estimator.actuator.time_constant", "s", Belief<&Beliefs::time_constant>,
       "the actuator lag the filter believes, part of its input model; 0: not told; null: "
       "actuator.time_constant"},
  };
  // null (NaN) takes the true value.
  for (const Row& row : rows) {
    t.push_back(RealOrNull(row.key, row.unit, row.meaning, row.get,
                           std::numeric_limits<double>::quiet_NaN()));
  }
}

}  // namespace

void AddEstimatorKeys(Keys& t) {
  t.push_back(Choice(
      "estimator.kind",
      "ekf (the paper's 18-state EKF) or mh-ekf (two hypotheses, no force / force, "
      "doc/model.md \"Multiple hypotheses\")",
      {"ekf", "mh-ekf"},  // in the order of EstimatorOptions::Kind
      [](const Resolved& r) { return static_cast<int>(r.config.estimator.kind); },
      [](Resolved& r, int v) {
        r.config.estimator.kind = static_cast<EstimatorOptions::Kind>(v);
      }));
  AddMultipleHypothesisKeys(t);
  AddNoiseStdKeys(t);
  t.push_back(Int("estimator.prediction_substeps", "", "RK4 steps per prediction interval",
                  [](Resolved& r) { return &r.config.estimator.prediction_substeps; }));
  t.push_back(Real("estimator.unmeasured_point_std", "m",
                   "prior std of a force-point coordinate that is not measured (mean 0) and "
                   "bound on its estimate's std",
                   [](Resolved& r) { return &r.config.estimator.unmeasured_point_std; }));
  AddBeliefKeys(t);
  AddNumbers(t, "estimator.bias.",
             {{"process_std", "N", [](Resolved& r) { return &r.config.estimator.bias.process_std; },
               "(mh-ekf) per-step std of the random walk of a bias force at the centre of mass "
               "(what a model error leaves), estimated apart from the pushes and cancelled; 0: no "
               "bias"},
              {"initial_std", "N", [](Resolved& r) { return &r.config.estimator.bias.initial_std; },
               "(mh-ekf) prior std of the bias force (mean 0)"}});
}

void AddSensorKeys(Keys& t) {
  AddNumbers(t, "sensors.",
             {{"leg_length_std", "m", Sensor<&SensorOptions::leg_length_std>,
               "noise std of each measured leg length"},
              {"point_std", "m", Sensor<&SensorOptions::point_std>,
               "noise std of each coordinate of the measured force point"},
              {"leg_length_resolution", "m", Sensor<&SensorOptions::leg_length_resolution>,
               "encoder quantum: measured l = res·round((l + noise)/res); 0: none (the filter "
               "believes estimator.sensors.leg_length_resolution, by default this)"}});
  t.push_back(Int("sensors.delay", "samples",
                  "measurement delay: y_k is the measurement of t_(k−d), the first d samples "
                  "repeat y_0 (the filter believes estimator.sensors.delay, by default this)",
                  [](Resolved& r) { return &r.config.sensors.delay; }));
  KeySpec axes = Key("sensors.point_axes", Kind::kAxes, "",
                     "measured coordinates of the force point: any subset of [x, y, z] ([] = no "
                     "point sensor); unmeasured ones are NaN in y");
  axes.axes = [](Resolved& r) { return &r.config.sensors.point_axes; };
  t.push_back(axes);
}

}  // namespace stewart::spec_detail
