// The YAML experiment spec (spec.h): reading, `runs:` merging, `--set`
// overrides, sweep expansion, validation with file:line:column errors, the
// resolved YAML of every run and the key documentation. With
// yaml_diagnosis.cc (clearer parse errors), the only file that includes yaml-cpp.
//
// Design. Every layer of a spec (the top-level keys, each run's overrides,
// each `--set`, each sweep value) is flattened into leaves: dotted key →
// (YAML value, where it came from). Merging layers is then replacing leaves,
// which gives "maps merge recursively, scalars and sequences replace" for
// free, and every final value still knows its file, line and column, so a
// Validate() failure far from the parser points at the line that set it.
// The one exception to plain replacing: a layer that changes
// force.point.path drops the point keys of the earlier layers, so that
// `{path: circle}` over a fixed point does not inherit `position`.
// Defaults are never written into a layer: a resolved run starts from a
// default-constructed ScenarioConfig, and its resolved YAML is that config
// serialised back, so no default number is duplicated here.
#include "stewart/experiment/spec.h"
#include "stewart/model/geometry_check.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <utility>

#include "stewart/experiment/spec/yaml_diagnosis.h"
#include "stewart/experiment/spec/csv_table.h"
#include "stewart/model/platform_model.h"

namespace stewart {
namespace {

// ---------------------------------------------------------------------------
// Errors and locations.

std::string OneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

std::string FormatSpecError(const std::string& file, int line, int column, const std::string& key,
                            const std::string& message) {
  // No "FILE:0:0:" where a file has no line (a folder, a missing file);
  // overrides keep "--set:0:COL".
  std::string s = file + (line == 0 && column == 0 && file != "--set"
                              ? std::string(": ")
                              : ":" + std::to_string(line) + ":" + std::to_string(column) + ": ");
  if (!key.empty()) s += key + ": ";
  return OneLine(s + message);
}

/// Where a layer came from: a spec file, or one `--set` argument.
struct Source {
  std::string file;          // file name, or "--set"
  bool is_override = false;  // a --set argument: line 0, columns within `argument`
  int column_offset = 0;     // 0-based column of the YAML value within `argument`
  std::string argument;      // the whole KEY=VALUE (overrides only)
};
using SourcePtr = std::shared_ptr<const Source>;

struct Location {
  std::string file;
  int line = 0;        // 1-based, 0 when unknown
  int column = 0;      // 1-based, 0 when unknown
  std::string suffix;  // appended to messages, e.g. " (in --set 'a=b')"
};

Location LocationOf(const YAML::Node& node, const Source& source) {
  Location loc;
  loc.file = source.file;
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  if (source.is_override) {
    loc.line = 0;
    loc.column = source.column_offset + (mark.is_null() ? 0 : mark.column) + 1;
    loc.suffix = " (in --set '" + source.argument + "')";
  } else if (!mark.is_null()) {
    loc.line = mark.line + 1;
    loc.column = mark.column + 1;
  }
  return loc;
}

/// yaml-cpp's message of a parse error. Fuzz fix: its nesting limit (a
/// DepthGuard of 500 levels, which keeps the recursive parser off the end of
/// the stack) says only "bad file".
std::string YamlMessage(const YAML::Exception& e) {
  if (const auto* deep = dynamic_cast<const YAML::DeepRecursion*>(&e)) {
    return "nested too deeply (" + std::to_string(deep->depth()) + " levels)";
  }
  return e.msg;
}

[[noreturn]] void Fail(const Location& loc, const std::string& key, const std::string& message) {
  throw SpecError(loc.file, loc.line, loc.column, key, message + loc.suffix);
}

/// A short description of a node for "expected X, got Y" messages.
std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Scalar:
      return node.Tag() == "!" ? "the string \"" + node.Scalar() + "\"" : "'" + node.Scalar() + "'";
    default:
      return "nothing (null)";
  }
}

// ---------------------------------------------------------------------------
// Numbers: YAML 1.2 core-schema syntax, parsed without locale.

std::string FormatReal(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  std::string s(buf, res.ptr);
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::string mantissa = s.substr(0, e);
    if (mantissa.find('.') == std::string::npos) mantissa += ".0";
    return mantissa + "e" + std::to_string(std::stoi(s.substr(e + 1)));
  }
  if (s.find('.') == std::string::npos) s += ".0";
  return s;
}

// Fuzz fix: libstdc++'s std::regex matches recursively, a few stack frames
// per character, and overflowed the stack (SIGSEGV) on a number of ~50 000
// digits. No number needs this many characters: longer text is not a number.
constexpr std::size_t kMaxNumberText = 1000;

bool ParseRealText(const std::string& text, double* out) {
  if (text.size() > kMaxNumberText) return false;
  static const std::regex kFloat(R"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?)");
  static const std::regex kInf(R"([-+]?\.(inf|Inf|INF))");
  static const std::regex kNan(R"(\.(nan|NaN|NAN))");
  if (std::regex_match(text, kInf)) {
    *out = text[0] == '-' ? -std::numeric_limits<double>::infinity()
                          : std::numeric_limits<double>::infinity();
    return true;
  }
  if (std::regex_match(text, kNan)) {
    *out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (!std::regex_match(text, kFloat)) return false;
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);
  const char* last = text.data() + text.size();
  const auto res = std::from_chars(first, last, *out);
  // Out of range (1e999) is reported as such rather than silently clamped.
  return res.ec == std::errc() && res.ptr == last;
}

bool ParseIntegerText(const std::string& text, long long* out) {
  if (text.size() > kMaxNumberText) return false;
  static const std::regex kInt(R"([-+]?[0-9]+)");
  if (!std::regex_match(text, kInt)) return false;
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);
  const char* last = text.data() + text.size();
  const auto res = std::from_chars(first, last, *out);
  return res.ec == std::errc() && res.ptr == last;
}

// ---------------------------------------------------------------------------
// The key table: every leaf key of the spec, in file order.

/// A run being resolved: the config plus the keys that are not part of it.
struct Resolved {
  std::string name = "experiment";
  ScenarioConfig config;
  int output_every = 1;
};

// kPath: a file name or null (none); kEvents: the list of force.events;
// kAxes: a subset of [x, y, z].
enum class Kind {
  kText, kBool, kReal, kRealOrNull, kReals, kUnsigned, kInt, kChoice, kPath, kEvents, kAxes
};
enum class PointPath { kAny, kFixed, kCircle };

struct KeySpec {
  std::string key;
  Kind kind = Kind::kReal;
  std::string unit;
  std::string meaning;
  int size = 1;                               // kReal, kRealOrNull: 1; kReals: N
  double* (*reals)(Resolved&) = nullptr;      // kReal, kRealOrNull, kReals
  double null_value = 0;                      // kRealOrNull: the value null stands for
  bool nullable = false;                      // kReals: null stands for all NaN
  bool reject_negative = false;               // kRealOrNull: a negative number is an error
  std::string* (*text)(Resolved&) = nullptr;  // kText
  bool* (*flag)(Resolved&) = nullptr;         // kBool
  std::uint64_t* (*unsigned_value)(Resolved&) = nullptr;  // kUnsigned
  int* (*integer)(Resolved&) = nullptr;                   // kInt
  std::vector<std::string> choices;                       // kChoice, by enum value
  int (*get_choice)(const Resolved&) = nullptr;
  void (*set_choice)(Resolved&, int) = nullptr;
  PointPath applies = PointPath::kAny;  // force.point keys of one path only
  bool design = false;  // a design.* key: `reals` etc. address config.platform of a view (below)
  std::array<bool, 3>* (*axes)(Resolved&) = nullptr;  // kAxes: a subset of [x, y, z]
};

KeySpec Key(std::string key, Kind kind, std::string unit, std::string meaning) {
  KeySpec k;
  k.key = std::move(key);
  k.kind = kind;
  k.unit = std::move(unit);
  k.meaning = std::move(meaning);
  return k;
}
KeySpec Real(std::string key, std::string unit, std::string meaning, double* (*get)(Resolved&)) {
  KeySpec k = Key(std::move(key), Kind::kReal, std::move(unit), std::move(meaning));
  k.reals = get;
  return k;
}
// A number where null (or .inf) means "none": infinity.
KeySpec RealOrNone(std::string key, std::string unit, std::string meaning,
                   double* (*get)(Resolved&)) {
  KeySpec k = Key(std::move(key), Kind::kRealOrNull, std::move(unit), std::move(meaning));
  k.reals = get;
  k.null_value = std::numeric_limits<double>::infinity();
  return k;
}
KeySpec Reals(std::string key, int size, std::string unit, std::string meaning,
              double* (*get)(Resolved&)) {
  KeySpec k = Key(std::move(key), Kind::kReals, std::move(unit), std::move(meaning));
  k.reals = get;
  k.size = size;
  return k;
}
KeySpec Int(std::string key, std::string unit, std::string meaning, int* (*get)(Resolved&)) {
  KeySpec k = Key(std::move(key), Kind::kInt, std::move(unit), std::move(meaning));
  k.integer = get;
  return k;
}

// The keys of force profiles, the initial state and the reference
// (doc/model.md "Force profiles, initial state, reference trajectories").
void AddScenarioKeys(std::vector<KeySpec>& t) {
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
  {
    KeySpec k = Key("force.events", Kind::kEvents, "N, s, m",
                    "list of pushes {vector, on, off (null: never), point (fixed; default "
                    "force.point), ramp (default force.ramp)} in time order, not overlapping; "
                    "replaces force.vector, on and off");
    t.push_back(k);
  }
  {
    KeySpec k = Key("force.profile", Kind::kPath, "",
                    "CSV file t,fx,fy,fz,rx,ry,rz (s, N, m; path relative to the spec): the force "
                    "and point, linearly interpolated, zero force outside its times; replaces the "
                    "step and events; null: none");
    k.text = [](Resolved& r) { return &r.config.force.profile_file; };
    t.push_back(k);
  }
  {
    KeySpec k = Reals("initial.pose", 6, "m, rad",
                      "initial true pose [x, y, z, θx, θy, θz]; null: platform.home",
                      [](Resolved& r) { return r.config.initial.pose.data(); });
    k.nullable = true;
    t.push_back(k);
  }
  t.push_back(Reals("initial.twist", 6, "m/s, rad/s", "initial true twist [ṫ, ω]",
                    [](Resolved& r) { return r.config.initial.twist.data(); }));
  {
    KeySpec k = Key("initial.filter_from_truth", Kind::kBool, "",
                    "start the filter from the true initial state instead of its prior (home at "
                    "rest)");
    k.flag = [](Resolved& r) { return &r.config.initial.filter_from_truth; };
    t.push_back(k);
  }
  {
    KeySpec k = Key("reference.path", Kind::kChoice, "",
                    "pose the controller tracks: hold (home), sinusoid (amplitude, phase, "
                    "frequency) or profile (reference.profile)");
    k.choices = {"hold", "sinusoid", "profile"};  // in the order of ReferenceOptions::Path
    k.get_choice = [](const Resolved& r) { return static_cast<int>(r.config.reference.path); };
    k.set_choice = [](Resolved& r, int v) {
      r.config.reference.path = static_cast<ReferenceOptions::Path>(v);
    };
    t.push_back(k);
  }
  t.push_back(Reals("reference.amplitude", 6, "m, rad",
                    "(sinusoid) amplitude per pose axis of home + amplitude·sin(2π·frequency·t + "
                    "phase)",
                    [](Resolved& r) { return r.config.reference.amplitude.data(); }));
  t.push_back(Reals("reference.phase", 6, "rad", "(sinusoid) phase per pose axis",
                    [](Resolved& r) { return r.config.reference.phase.data(); }));
  t.push_back(Real("reference.frequency", "Hz", "(sinusoid) frequency",
                   [](Resolved& r) { return &r.config.reference.frequency; }));
  {
    KeySpec k = Key("reference.profile", Kind::kPath, "",
                    "(profile) CSV file t,x,y,z,theta_x,theta_y,theta_z (s, m, rad; path relative "
                    "to the spec): cubic Hermite, continuous velocity, the end poses held outside");
    k.text = [](Resolved& r) { return &r.config.reference.profile_file; };
    t.push_back(k);
  }
}

std::vector<KeySpec> MakeKeyTable() {
  std::vector<KeySpec> t;
  {
    KeySpec k = Key("name", Kind::kText, "",
                    "experiment name: the output results/<name>.h5 and, without runs:, the run's "
                    "name (non-empty, no '/'); default: the spec file's name without extension");
    k.text = [](Resolved& r) { return &r.name; };
    t.push_back(k);
  }
  {
    KeySpec k = Key("seed", Kind::kUnsigned, "",
                    "seed of the measurement-noise generator (non-negative integer)");
    k.unsigned_value = [](Resolved& r) { return &r.config.seed; };
    t.push_back(k);
  }
  t.push_back(
      Real("duration", "s", "simulated time", [](Resolved& r) { return &r.config.duration; }));
  t.push_back(Real("sample_period", "s",
                   "sample period of sensors, estimator and controller (zero-order hold)",
                   [](Resolved& r) { return &r.config.sample_period; }));
  t.push_back(Real("platform.base_radius", "m", "radius of the circle of base joints (plane z = 0)",
                   [](Resolved& r) { return &r.config.platform.base_radius; }));
  t.push_back(Real("platform.platform_radius", "m", "radius of the circle of platform joints",
                   [](Resolved& r) { return &r.config.platform.platform_radius; }));
  t.push_back(Reals("platform.base_angles_deg", 6, "deg", "angles of the six base joints",
                    [](Resolved& r) { return r.config.platform.base_angles_deg.data(); }));
  t.push_back(Reals("platform.platform_angles_deg", 6, "deg", "angles of the six platform joints",
                    [](Resolved& r) { return r.config.platform.platform_angles_deg.data(); }));
  t.push_back(Reals("platform.home", 6, "m, rad",
                    "home pose [x, y, z, θx, θy, θz]: initial pose and reference of the controller",
                    [](Resolved& r) { return r.config.platform.home.data(); }));
  t.push_back(Real("platform.mass", "kg", "mass of the platform",
                   [](Resolved& r) { return &r.config.platform.mass; }));
  t.push_back(Reals("platform.inertia", 3, "kg·m²",
                    "principal moments of inertia about the centre of mass, platform axes",
                    [](Resolved& r) { return r.config.platform.inertia.data(); }));
  t.push_back(Real("platform.gravity", "m/s²", "gravitational acceleration, along −z",
                   [](Resolved& r) { return &r.config.platform.gravity; }));
  // design.*: the same keys for the model of the controller and the filter.
  for (std::size_t i = 0, n = t.size(); i < n; ++i) {
    if (t[i].key.rfind("platform.", 0) != 0) continue;
    KeySpec k = t[i];
    k.key = "design." + k.key.substr(9);
    k.meaning = "design model (controller and filter): " + k.meaning + "; missing: the run's " +
                t[i].key;
    k.design = true;
    t.push_back(k);
  }
  {
    KeySpec k = Key("plant.method", Kind::kChoice, "",
                    "CVODE method: bdf (BDF, Newton, dense Jacobian) or adams (Adams–Moulton, "
                    "fixed point)");
    k.choices = {"bdf", "adams"};  // in the order of PlantOptions::Method
    k.get_choice = [](const Resolved& r) { return static_cast<int>(r.config.plant.method); };
    k.set_choice = [](Resolved& r, int v) {
      r.config.plant.method = static_cast<PlantOptions::Method>(v);
    };
    t.push_back(k);
  }
  t.push_back(Real("plant.rtol", "", "CVODE relative tolerance",
                   [](Resolved& r) { return &r.config.plant.rtol; }));
  t.push_back(Real("plant.atol", "state units", "CVODE absolute tolerance",
                   [](Resolved& r) { return &r.config.plant.atol; }));
  t.push_back(Int("plant.max_steps", "", "maximum CVODE steps within one integration piece",
                  [](Resolved& r) { return &r.config.plant.max_steps; }));
  t.push_back(Reals("controller.poles", 2, "1/s",
                    "closed-loop poles (λ₁, λ₂) of every axis, both negative",
                    [](Resolved& r) { return r.config.controller.poles.data(); }));
  {
    KeySpec k = Key("controller.feedforward", Kind::kBool, "",
                    "cancel the estimated external wrench (true or false)");
    k.flag = [](Resolved& r) { return &r.config.controller.feedforward; };
    t.push_back(k);
  }
  {
    KeySpec k = Key("controller.kind", Kind::kChoice, "",
                    "state feedback: pole-placement (controller.poles) or lqr (controller.lqr.*, "
                    "K = −R⁻¹DᵀP)");
    k.choices = {"pole-placement", "lqr"};  // in the order of ControllerOptions::Kind
    k.get_choice = [](const Resolved& r) { return static_cast<int>(r.config.controller.kind); };
    k.set_choice = [](Resolved& r, int v) {
      r.config.controller.kind = static_cast<ControllerOptions::Kind>(v);
    };
    t.push_back(k);
  }
  t.push_back(Reals("controller.lqr.state_weights", 12, "1/(state unit)²",
                    "(lqr) diagonal of Q, order t, θ, ṫ, ω; pose weights > 0, velocity weights ≥ 0",
                    [](Resolved& r) { return r.config.controller.lqr.state_weights.data(); }));
  t.push_back(Reals("controller.lqr.input_weights", 6, "1/N²",
                    "(lqr) diagonal of R, legs 1…6, each > 0",
                    [](Resolved& r) { return r.config.controller.lqr.input_weights.data(); }));
  {
    KeySpec k = Key("controller.reference_feedforward", Kind::kBool, "",
                    "add the leg forces the reference motion needs, B(q_ref)⁻¹ w_ref − u₀ "
                    "(true or false)");
    k.flag = [](Resolved& r) { return &r.config.controller.reference_feedforward; };
    t.push_back(k);
  }
  {
    KeySpec k = Key("estimator.kind", Kind::kChoice, "",
                    "ekf (the paper's 18-state EKF) or mh-ekf (two hypotheses, no force / force, "
                    "doc/model.md \"Multiple hypotheses\")");
    k.choices = {"ekf", "mh-ekf"};  // in the order of EstimatorOptions::Kind
    k.get_choice = [](const Resolved& r) { return static_cast<int>(r.config.estimator.kind); };
    k.set_choice = [](Resolved& r, int v) {
      r.config.estimator.kind = static_cast<EstimatorOptions::Kind>(v);
    };
    t.push_back(k);
  }
  t.push_back(Real("estimator.mh.onset_rate", "1/s",
                   "(mh-ekf) rate of force onsets: P(no force → force) per sample = rate × "
                   "sample_period",
                   [](Resolved& r) { return &r.config.estimator.mh.onset_rate; }));
  t.push_back(Real("estimator.mh.release_rate", "1/s",
                   "(mh-ekf) rate of force releases: P(force → no force) per sample = rate × "
                   "sample_period",
                   [](Resolved& r) { return &r.config.estimator.mh.release_rate; }));
  t.push_back(Real("estimator.mh.onset_force_std", "N",
                   "(mh-ekf) std of the force prior when the force hypothesis is seeded from the "
                   "no-force one",
                   [](Resolved& r) { return &r.config.estimator.mh.onset_force_std; }));
  t.push_back(Real("estimator.mh.onset_lag", "s",
                   "(mh-ekf) how long a seeded force may already have acted: the seed "
                   "correlates it with the motion it caused",
                   [](Resolved& r) { return &r.config.estimator.mh.onset_lag; }));
  {
    KeySpec k = Key("estimator.mh.mixing", Kind::kChoice, "",
                    "(mh-ekf) prune (one surviving history per hypothesis, Eriksson & Isaksson "
                    "1996) or imm (textbook IMM moment mixing: noisy steady force, see "
                    "doc/model.md)");
    k.choices = {"prune", "imm"};  // in the order of EstimatorOptions::MultipleHypothesis::Mixing
    k.get_choice = [](const Resolved& r) { return static_cast<int>(r.config.estimator.mh.mixing); };
    k.set_choice = [](Resolved& r, int v) {
      r.config.estimator.mh.mixing = static_cast<EstimatorOptions::MultipleHypothesis::Mixing>(v);
    };
    t.push_back(k);
  }
  t.push_back(Real("estimator.process_std.position", "m",
                   "per-step process-noise std of the position",
                   [](Resolved& r) { return &r.config.estimator.process_std.position; }));
  t.push_back(Real("estimator.process_std.angle", "rad", "per-step process-noise std of the angles",
                   [](Resolved& r) { return &r.config.estimator.process_std.angle; }));
  t.push_back(Real("estimator.process_std.velocity", "m/s",
                   "per-step process-noise std of the linear velocity",
                   [](Resolved& r) { return &r.config.estimator.process_std.velocity; }));
  t.push_back(Real("estimator.process_std.angular_velocity", "rad/s",
                   "per-step process-noise std of the angular velocity",
                   [](Resolved& r) { return &r.config.estimator.process_std.angular_velocity; }));
  t.push_back(Real("estimator.process_std.force", "N",
                   "per-step process-noise std of the external force",
                   [](Resolved& r) { return &r.config.estimator.process_std.force; }));
  t.push_back(Real("estimator.process_std.point", "m",
                   "per-step process-noise std of the force point",
                   [](Resolved& r) { return &r.config.estimator.process_std.point; }));
  t.push_back(Real("estimator.initial_std.position", "m", "initial std of the position estimate",
                   [](Resolved& r) { return &r.config.estimator.initial_std.position; }));
  t.push_back(Real("estimator.initial_std.angle", "rad", "initial std of the angle estimate",
                   [](Resolved& r) { return &r.config.estimator.initial_std.angle; }));
  t.push_back(Real("estimator.initial_std.velocity", "m/s",
                   "initial std of the linear-velocity estimate",
                   [](Resolved& r) { return &r.config.estimator.initial_std.velocity; }));
  t.push_back(Real("estimator.initial_std.angular_velocity", "rad/s",
                   "initial std of the angular-velocity estimate",
                   [](Resolved& r) { return &r.config.estimator.initial_std.angular_velocity; }));
  t.push_back(Real("estimator.initial_std.force", "N", "initial std of the force estimate",
                   [](Resolved& r) { return &r.config.estimator.initial_std.force; }));
  {
    KeySpec k = Key("estimator.initial_std.point", Kind::kRealOrNull, "m",
                    "initial std of the force-point estimate; null: the sensors' point_std");
    k.reals = [](Resolved& r) { return &r.config.estimator.initial_std.point; };
    k.null_value = EstimatorOptions{}.initial_std.point;  // the struct's sentinel
    k.reject_negative = true;
    t.push_back(k);
  }
  t.push_back(Int("estimator.prediction_substeps", "", "RK4 steps per prediction interval",
                  [](Resolved& r) { return &r.config.estimator.prediction_substeps; }));
  t.push_back(Real("estimator.unmeasured_point_std", "m",
                   "prior std of a force-point coordinate that is not measured (mean 0) and "
                   "bound on its estimate's std",
                   [](Resolved& r) { return &r.config.estimator.unmeasured_point_std; }));
  t.push_back(Real("sensors.leg_length_std", "m", "noise std of each measured leg length",
                   [](Resolved& r) { return &r.config.sensors.leg_length_std; }));
  t.push_back(Real("sensors.point_std", "m",
                   "noise std of each coordinate of the measured force point",
                   [](Resolved& r) { return &r.config.sensors.point_std; }));
  t.push_back(Real("sensors.leg_length_resolution", "m",
                   "encoder quantum: measured l = res·round((l + noise)/res); 0: none (the "
                   "filter is not told)",
                   [](Resolved& r) { return &r.config.sensors.leg_length_resolution; }));
  t.push_back(Int("sensors.delay", "samples",
                  "measurement delay: y_k is the measurement of t_(k−d), the first d samples "
                  "repeat y_0 (the filter is not told)",
                  [](Resolved& r) { return &r.config.sensors.delay; }));
  {
    KeySpec k = Key("sensors.point_axes", Kind::kAxes, "",
                    "measured coordinates of the force point: any subset of [x, y, z] ([] = no "
                    "point sensor); unmeasured ones are NaN in y");
    k.axes = [](Resolved& r) { return &r.config.sensors.point_axes; };
    t.push_back(k);
  }
  t.push_back(Reals("force.vector", 3, "N", "external force, base-frame axes",
                    [](Resolved& r) { return r.config.force.vector.data(); }));
  t.push_back(Real("force.on", "s", "time the force switches on",
                   [](Resolved& r) { return &r.config.force.on; }));
  t.push_back(RealOrNone("force.off", "s", "time the force switches off; null or .inf: never",
                         [](Resolved& r) { return &r.config.force.off; }));
  {
    KeySpec k = Key("force.point.path", Kind::kChoice, "",
                    "path of the point of application: fixed (position) or circle (radius, "
                    "period, phase)");
    k.choices = {"fixed", "circle"};  // in the order of ForcePointPath::Kind
    k.get_choice = [](const Resolved& r) { return static_cast<int>(r.config.force.point.kind); };
    k.set_choice = [](Resolved& r, int v) {
      r.config.force.point.kind = static_cast<ForcePointPath::Kind>(v);
    };
    t.push_back(k);
  }
  {
    KeySpec k = Reals("force.point.position", 3, "m",
                      "(fixed) point of application from the platform origin, base-frame axes",
                      [](Resolved& r) { return r.config.force.point.position.data(); });
    k.applies = PointPath::kFixed;
    t.push_back(k);
  }
  {
    KeySpec k =
        Real("force.point.radius", "m", "(circle) radius of r(t) = radius (cos φ, sin φ, 0)",
             [](Resolved& r) { return &r.config.force.point.radius; });
    k.applies = PointPath::kCircle;
    t.push_back(k);
  }
  {
    KeySpec k =
        Real("force.point.period", "s", "(circle) time of one counter-clockwise turn, seen from +z",
             [](Resolved& r) { return &r.config.force.point.period; });
    k.applies = PointPath::kCircle;
    t.push_back(k);
  }
  {
    KeySpec k = Real("force.point.phase", "rad", "(circle) angle φ at t = 0",
                     [](Resolved& r) { return &r.config.force.point.phase; });
    k.applies = PointPath::kCircle;
    t.push_back(k);
  }
  AddScenarioKeys(t);
  t.push_back(RealOrNone("actuator.force_limit", "N",
                         "leg force limit |u_i|: commands beyond it are clipped and counted "
                         "(metrics/saturated_samples); null or .inf: none",
                         [](Resolved& r) { return &r.config.actuator.force_limit; }));
  t.push_back(Real("actuator.stroke_min", "m",
                   "shortest leg length of the stroke range; a shorter leg stops the run",
                   [](Resolved& r) { return &r.config.actuator.stroke_min; }));
  t.push_back(RealOrNone("actuator.stroke_max", "m",
                         "longest leg length of the stroke range; a longer leg stops the run; "
                         "null or .inf: none",
                         [](Resolved& r) { return &r.config.actuator.stroke_max; }));
  t.push_back(Real("actuator.time_constant", "s",
                   "first-order lag τ u̇ = u_cmd − u of each leg force, u(0) = u₀; 0: ideal",
                   [](Resolved& r) { return &r.config.actuator.time_constant; }));
  t.push_back(Real("monitor.nis_limit", "1",
                   "NIS above which the filter counts as diverging (default 100 × the 99.9% "
                   "quantile of χ²(9))",
                   [](Resolved& r) { return &r.config.monitor.nis_limit; }));
  t.push_back(Real("monitor.nis_window", "s",
                   "how long the NIS must stay above nis_limit to stop the run as diverged",
                   [](Resolved& r) { return &r.config.monitor.nis_window; }));
  t.push_back(Real("monitor.min_leg_length", "m",
                   "a true leg shorter than this is a degenerate pose and stops the run",
                   [](Resolved& r) { return &r.config.monitor.min_leg_length; }));
  t.push_back(Real("monitor.angle_chart_margin", "rad",
                   "the true or estimated θy closer than this to ±π/2 (where the X-Y-Z angles "
                   "and E(θ) are singular; cond E(θ) ≈ 2/cos θy, 10 at the default) stops the "
                   "run; 0: off",
                   [](Resolved& r) { return &r.config.monitor.angle_chart_margin; }));
  t.push_back(Real("monitor.min_joint_height", "m",
                   "a platform joint (or the platform origin) lower than this above the base "
                   "plane z = 0 stops the run; -.inf: off",
                   [](Resolved& r) { return &r.config.monitor.min_joint_height; }));
  t.push_back(Real("monitor.min_conditioning", "1",
                   "σ_min/σ_max of the true B(q) below this (near a singular configuration; the "
                   "reference workspace stays above 0.098) stops the run; 0: off",
                   [](Resolved& r) { return &r.config.monitor.min_conditioning; }));
  t.push_back(Real("metrics.steady_from", "s", "start of the window of steady_angle_error",
                   [](Resolved& r) { return &r.config.steady_from; }));
  t.push_back(Int("output.every", "", "keep every Nth sample in the trace (positive integer)",
                  [](Resolved& r) { return &r.output_every; }));
  return t;
}

const std::vector<KeySpec>& KeyTable() {
  static const std::vector<KeySpec> table = MakeKeyTable();
  return table;
}

const KeySpec* FindLeaf(const std::string& key) {
  for (const KeySpec& k : KeyTable()) {
    if (k.key == key) return &k;
  }
  return nullptr;
}

/// The keys that name maps of leaves ("platform", "estimator.process_std", …).
const std::set<std::string>& MapKeys() {
  static const std::set<std::string> maps = [] {
    std::set<std::string> s;
    for (const KeySpec& k : KeyTable()) {
      for (auto dot = k.key.find('.'); dot != std::string::npos; dot = k.key.find('.', dot + 1)) {
        s.insert(k.key.substr(0, dot));
      }
    }
    return s;
  }();
  return maps;
}

bool IsMapKey(const std::string& key) { return key.empty() || MapKeys().count(key) > 0; }

const char kPointPathKey[] = "force.point.path";
const char kPointPrefix[] = "force.point.";

// ---------------------------------------------------------------------------
// "Did you mean": the known key nearest by edit distance.

}  // namespace

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

namespace {

std::string Suggest(const std::string& key, bool with_structure) {
  std::vector<std::string> candidates;
  for (const KeySpec& k : KeyTable()) candidates.push_back(k.key);
  candidates.insert(candidates.end(), MapKeys().begin(), MapKeys().end());
  if (with_structure) {
    candidates.push_back("runs");
    candidates.push_back("sweep");
  }
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    const std::size_t d = EditDistance(key, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

[[noreturn]] void FailUnknownKey(const Location& loc, const std::string& key, bool with_structure) {
  Fail(loc, key, "unknown key; did you mean '" + Suggest(key, with_structure) + "'?");
}

// ---------------------------------------------------------------------------
// Layers of leaves.

// yaml-cpp nodes are references: assigning one Node to another writes
// through to the node it refers to (and so into the parsed document). Nodes
// are therefore only ever copy-constructed here, never assigned: layers are
// maps updated by erase + emplace (Put), and what must be remembered about a
// node beyond its value is kept as a Location.
struct Leaf {
  YAML::Node value;
  YAML::Node locator;  // the node errors point at: the value, or its key when the value is empty
  SourcePtr source;
};
using Layer = std::map<std::string, Leaf>;

void Put(Layer& layer, const std::string& key, const Leaf& leaf) {
  layer.erase(key);
  layer.emplace(key, leaf);
}

Location LocationOf(const Leaf& leaf) { return LocationOf(leaf.locator, *leaf.source); }

std::string Join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

/// Throws on a non-scalar or repeated key of a map (yaml-cpp keeps duplicates).
void CheckMapKeys(const YAML::Node& map, const std::string& prefix, const Source& source) {
  std::map<std::string, YAML::Node> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) {
      Fail(LocationOf(it->first, source), prefix.empty() ? "(key)" : prefix,
           "keys must be plain names, got " + Describe(it->first));
    }
    const std::string& name = it->first.Scalar();
    const auto found = seen.find(name);
    if (found != seen.end()) {
      const Location first = LocationOf(found->second, source);
      Fail(LocationOf(it->first, source), Join(prefix, name),
           "duplicate key (first given at line " + std::to_string(first.line) + ")");
    }
    seen.emplace(name, it->first);
  }
}

void DecodeLeaf(const KeySpec& spec, const Leaf& leaf, Resolved& r);

/// Flattens `node`, the value of the known key `key` ("" for a whole
/// document), into leaves. `key_node` is the node of its key, if any.
void Flatten(const YAML::Node& node, const YAML::Node* key_node, const std::string& key,
             const SourcePtr& source, Layer& out) {
  if (const KeySpec* spec = FindLeaf(key)) {
    // An empty value (`off:`) has no mark of its own: point at its key.
    const Leaf leaf{node, node.IsNull() && key_node ? *key_node : node, source};
    Resolved scratch;  // type-check now, even if a later layer replaces the value
    DecodeLeaf(*spec, leaf, scratch);
    Put(out, key, leaf);
    return;
  }
  if (node.IsNull()) return;  // `platform:` with every child commented out
  if (!node.IsMap()) {
    Fail(LocationOf(node, *source), key, "expected a map of keys, got " + Describe(node));
  }
  CheckMapKeys(node, key, *source);
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string child = Join(key, it->first.Scalar());
    if (!FindLeaf(child) && !IsMapKey(child)) {
      FailUnknownKey(LocationOf(it->first, *source), child, key.empty());
    }
    Flatten(it->second, &it->first, child, source, out);
  }
}

std::string PathOf(const Layer& layer) {
  const auto it = layer.find(kPointPathKey);
  return it == layer.end() ? "" : it->second.value.Scalar();
}

/// `target` ← `layer`: leaves replace leaves, except that a layer changing
/// force.point.path drops the earlier point keys of the other path.
void Merge(Layer& target, const Layer& layer) {
  const std::string new_path = PathOf(layer);
  if (!new_path.empty()) {
    std::string old_path = PathOf(target);
    if (old_path.empty()) {  // the default path
      const KeySpec& path_spec = *FindLeaf(kPointPathKey);
      old_path = path_spec.choices[path_spec.get_choice(Resolved{})];
    }
    if (new_path != old_path) {
      for (auto it = target.begin(); it != target.end();) {
        it = it->first.rfind(kPointPrefix, 0) == 0 ? target.erase(it) : std::next(it);
      }
    }
  }
  for (const auto& [key, leaf] : layer) Put(target, key, leaf);
}

// ---------------------------------------------------------------------------
// Leaves → Resolved.

double DecodeReal(const YAML::Node& node, const std::string& key, const Location& loc) {
  double v = 0;
  if (!node.IsScalar() || node.Tag() == "!" || !ParseRealText(node.Scalar(), &v)) {
    Fail(loc, key, "expected a number, got " + Describe(node));
  }
  return v;
}

long long DecodeInteger(const YAML::Node& node, const std::string& key, const Location& loc) {
  long long v = 0;
  if (!node.IsScalar() || node.Tag() == "!" || !ParseIntegerText(node.Scalar(), &v)) {
    Fail(loc, key, "expected an integer, got " + Describe(node));
  }
  return v;
}

/// `size` numbers of the sequence `node` into `out`.
void DecodeRealsInto(const YAML::Node& node, int size, const std::string& key, const Location& loc,
                     const Source& source, double* out) {
  const std::string expected = "a sequence of " + std::to_string(size) + " numbers";
  if (!node.IsSequence()) Fail(loc, key, "expected " + expected + ", got " + Describe(node));
  if (static_cast<int>(node.size()) != size) {
    Fail(loc, key,
         "expected " + expected + ", got " + std::to_string(node.size()) + " element" +
             (node.size() == 1 ? "" : "s"));
  }
  for (int i = 0; i < size; ++i) {
    const YAML::Node element = node[i];
    out[i] = DecodeReal(element, key + "[" + std::to_string(i) + "]", LocationOf(element, source));
  }
}

/// force.events: a sequence of maps {vector, on, off, point, ramp}.
std::vector<ForceEvent> DecodeEvents(const std::string& key, const Leaf& leaf) {
  const YAML::Node& node = leaf.value;
  const Source& source = *leaf.source;
  std::vector<ForceEvent> events;
  if (node.IsNull()) return events;
  const char kFields[] = "{vector, on, off, point, ramp}";
  if (!node.IsSequence()) {
    Fail(LocationOf(leaf), key,
         std::string("expected a sequence of events ") + kFields + ", got " + Describe(node));
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node e = node[i];
    const std::string event_key = key + "." + std::to_string(i);
    const Location event_location = LocationOf(e, source);
    if (!e.IsMap()) {
      Fail(event_location, event_key, std::string("expected a map ") + kFields + ", got " +
                                          Describe(e));
    }
    CheckMapKeys(e, event_key, source);
    ForceEvent event;
    bool has_vector = false, has_on = false;
    for (auto it = e.begin(); it != e.end(); ++it) {
      const std::string name = it->first.Scalar();
      const std::string field = event_key + "." + name;
      const YAML::Node value = it->second;
      const Location at = LocationOf(value.IsNull() ? it->first : value, source);
      if (name == "vector") {
        DecodeRealsInto(value, 3, field, at, source, event.vector.data());
        has_vector = true;
      } else if (name == "point") {
        DecodeRealsInto(value, 3, field, at, source, event.point.data());
        event.has_point = true;
      } else if (name == "on") {
        event.on = DecodeReal(value, field, at);
        has_on = true;
      } else if (name == "off") {
        event.off = value.IsNull() ? std::numeric_limits<double>::infinity()
                                   : DecodeReal(value, field, at);
      } else if (name == "ramp") {
        event.ramp = DecodeReal(value, field, at);
        if (std::isnan(event.ramp)) Fail(at, field, "must be a number >= 0, got .nan");
      } else {
        Fail(LocationOf(it->first, source), field,
             "unknown key; an event has vector, on, off, point and ramp");
      }
    }
    if (!has_vector) Fail(event_location, event_key + ".vector", "every event needs a vector");
    if (!has_on) Fail(event_location, event_key + ".on", "every event needs an on time");
    events.push_back(event);
  }
  return events;
}

// A design.* key reads and writes the platform of a view whose platform is
// the run's design model (the platform until a design key is given).
KeySpec AsPlatformKey(const KeySpec& spec) {
  KeySpec k = spec;
  k.design = false;
  return k;
}
Resolved DesignView(const Resolved& r) {
  Resolved view;
  view.config.platform = r.config.DesignPlatform();
  return view;
}

void DecodeLeaf(const KeySpec& spec, const Leaf& leaf, Resolved& r) {
  if (spec.design) {
    Resolved view = DesignView(r);
    DecodeLeaf(AsPlatformKey(spec), leaf, view);
    r.config.design = view.config.platform;
    return;
  }
  const YAML::Node& node = leaf.value;
  const Location loc = LocationOf(leaf);
  switch (spec.kind) {
    case Kind::kText:
      if (!node.IsScalar()) Fail(loc, spec.key, "expected a string, got " + Describe(node));
      *spec.text(r) = node.Scalar();
      return;
    case Kind::kBool: {
      static const std::set<std::string> kTrue{"true", "True", "TRUE"};
      static const std::set<std::string> kFalse{"false", "False", "FALSE"};
      if (!node.IsScalar() || node.Tag() == "!" ||
          (!kTrue.count(node.Scalar()) && !kFalse.count(node.Scalar()))) {
        Fail(loc, spec.key, "expected true or false, got " + Describe(node));
      }
      *spec.flag(r) = kTrue.count(node.Scalar()) > 0;
      return;
    }
    case Kind::kReal:
      *spec.reals(r) = DecodeReal(node, spec.key, loc);
      return;
    case Kind::kRealOrNull:
      if (node.IsNull()) {
        *spec.reals(r) = spec.null_value;
        return;
      }
      *spec.reals(r) = DecodeReal(node, spec.key, loc);
      if (spec.reject_negative && *spec.reals(r) < 0) {
        Fail(loc, spec.key, "must be > 0 (or null for the default), got " + node.Scalar());
      }
      return;
    case Kind::kReals:
      if (spec.nullable && node.IsNull()) {
        std::fill(spec.reals(r), spec.reals(r) + spec.size,
                  std::numeric_limits<double>::quiet_NaN());
        return;
      }
      DecodeRealsInto(node, spec.size, spec.key, loc, *leaf.source, spec.reals(r));
      return;
    case Kind::kPath:
      if (node.IsNull()) {
        spec.text(r)->clear();
        return;
      }
      if (!node.IsScalar()) Fail(loc, spec.key, "expected a file name, got " + Describe(node));
      *spec.text(r) = node.Scalar();
      return;
    case Kind::kEvents:
      r.config.force.events = DecodeEvents(spec.key, leaf);
      return;
    case Kind::kUnsigned: {
      const std::string text = node.IsScalar() ? node.Scalar() : "";
      const auto digits = text.find_first_not_of('+');
      std::uint64_t v = 0;
      if (!text.empty() && text[0] == '-') {
        DecodeInteger(node, spec.key, loc);  // "expected an integer" for "-1.5"
        Fail(loc, spec.key, "must be a non-negative integer, got " + text);
      }
      if (!node.IsScalar() || node.Tag() == "!" || digits > 1 || text.empty() ||
          text.find_first_not_of("0123456789", digits) != std::string::npos ||
          std::from_chars(text.data() + digits, text.data() + text.size(), v).ec != std::errc()) {
        Fail(loc, spec.key, "expected a non-negative integer, got " + Describe(node));
      }
      *spec.unsigned_value(r) = v;
      return;
    }
    case Kind::kInt: {
      const long long v = DecodeInteger(node, spec.key, loc);
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
        Fail(loc, spec.key, "integer out of range: " + node.Scalar());
      }
      *spec.integer(r) = static_cast<int>(v);
      return;
    }
    case Kind::kAxes: {
      if (!node.IsSequence()) {
        Fail(loc, spec.key, "expected a sequence of axes (a subset of [x, y, z]), got " +
                                Describe(node));
      }
      std::array<bool, 3> axes{false, false, false};
      for (std::size_t i = 0; i < node.size(); ++i) {
        const YAML::Node element = node[i];
        const std::string key = spec.key + "[" + std::to_string(i) + "]";
        const Location at = LocationOf(element, *leaf.source);
        const std::string name = element.IsScalar() && element.Tag() != "!" ? element.Scalar() : "";
        const int a = name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1;
        if (a < 0) Fail(at, key, "unknown axis " + Describe(element) + "; expected x, y or z");
        if (axes[static_cast<std::size_t>(a)]) Fail(at, key, "axis " + name + " given twice");
        axes[static_cast<std::size_t>(a)] = true;
      }
      *spec.axes(r) = axes;
      return;
    }
    case Kind::kChoice: {
      for (std::size_t i = 0; i < spec.choices.size(); ++i) {
        if (node.IsScalar() && node.Tag() != "!" && node.Scalar() == spec.choices[i]) {
          spec.set_choice(r, static_cast<int>(i));
          return;
        }
      }
      std::string allowed;
      for (const std::string& c : spec.choices) allowed += (allowed.empty() ? "" : ", ") + c;
      Fail(loc, spec.key, "unknown value " + Describe(node) + "; expected one of: " + allowed);
    }
  }
}

/// Decodes merged leaves over a default config (no validation).
Resolved Decode(const Layer& leaves) {
  Resolved r;
  const KeySpec& path_spec = *FindLeaf(kPointPathKey);
  if (const auto it = leaves.find(kPointPathKey); it != leaves.end()) {
    DecodeLeaf(path_spec, it->second, r);
  }
  const PointPath path = r.config.force.point.kind == ForcePointPath::Kind::kFixed
                             ? PointPath::kFixed
                             : PointPath::kCircle;
  for (const KeySpec& spec : KeyTable()) {
    const auto it = leaves.find(spec.key);
    if (it == leaves.end()) continue;
    if (spec.applies != PointPath::kAny && spec.applies != path) {
      const std::string needed = spec.applies == PointPath::kFixed ? "fixed" : "circle";
      Fail(LocationOf(it->second), spec.key,
           "applies only to force.point.path: " + needed + ", but the path is " +
               path_spec.choices[path_spec.get_choice(r)]);
    }
    DecodeLeaf(spec, it->second, r);
  }
  return r;
}

// ---------------------------------------------------------------------------
// Resolved → YAML.

YAML::Node FlowReals(const double* v, int size) {
  YAML::Node seq(YAML::NodeType::Sequence);
  for (int i = 0; i < size; ++i) seq.push_back(FormatReal(v[i]));
  seq.SetStyle(YAML::EmitterStyle::Flow);
  return seq;
}

YAML::Node SerializeEvents(const std::vector<ForceEvent>& events) {
  YAML::Node seq(YAML::NodeType::Sequence);
  for (const ForceEvent& e : events) {
    YAML::Node map(YAML::NodeType::Map);
    map["vector"] = FlowReals(e.vector.data(), 3);
    map["on"] = FormatReal(e.on);
    map["off"] = FormatReal(e.off);
    if (e.has_point) map["point"] = FlowReals(e.point.data(), 3);
    if (!std::isnan(e.ramp)) map["ramp"] = FormatReal(e.ramp);
    map.SetStyle(YAML::EmitterStyle::Flow);
    seq.push_back(map);
  }
  seq.SetStyle(YAML::EmitterStyle::Flow);
  return seq;
}

YAML::Node SerializeValue(const KeySpec& spec, Resolved& r) {
  if (spec.design) {
    Resolved view = DesignView(r);
    return SerializeValue(AsPlatformKey(spec), view);
  }
  switch (spec.kind) {
    case Kind::kText:
      return YAML::Node(*spec.text(r));
    case Kind::kBool:
      return YAML::Node(*spec.flag(r) ? "true" : "false");
    case Kind::kReal:
      return YAML::Node(FormatReal(*spec.reals(r)));
    case Kind::kRealOrNull: {
      // The initial point std's sentinel (< 0) is written null; force.off
      // = ∞ is written .inf.
      const double v = *spec.reals(r);
      if (spec.reject_negative && v < 0) return YAML::Node(YAML::NodeType::Null);
      return YAML::Node(FormatReal(v));
    }
    case Kind::kPath:
      if (spec.text(r)->empty()) return YAML::Node(YAML::NodeType::Null);
      return YAML::Node(*spec.text(r));
    case Kind::kEvents:
      return SerializeEvents(r.config.force.events);
    case Kind::kReals: {
      const double* v = spec.reals(r);
      if (spec.nullable && std::all_of(v, v + spec.size, [](double x) { return std::isnan(x); })) {
        return YAML::Node(YAML::NodeType::Null);
      }
      return FlowReals(v, spec.size);
    }
    case Kind::kUnsigned:
      return YAML::Node(std::to_string(*spec.unsigned_value(r)));
    case Kind::kInt:
      return YAML::Node(std::to_string(*spec.integer(r)));
    case Kind::kChoice:
      return YAML::Node(spec.choices[spec.get_choice(r)]);
    case Kind::kAxes: {
      YAML::Node seq(YAML::NodeType::Sequence);
      const std::array<bool, 3>& axes = *spec.axes(r);
      for (int a = 0; a < 3; ++a) {
        if (axes[static_cast<std::size_t>(a)]) seq.push_back(std::string(1, static_cast<char>('x' + a)));
      }
      seq.SetStyle(YAML::EmitterStyle::Flow);
      return seq;
    }
  }
  return YAML::Node(YAML::NodeType::Null);
}

/// False for the keys a config does not use, which its resolved YAML leaves
/// out (and CheckKeyCombinations rejects): the step's keys beside
/// force.events or force.profile, the reference keys of another path.
bool UsedByConfig(const std::string& key, const ScenarioConfig& c) {
  const bool step_key = key == "force.vector" || key == "force.on" || key == "force.off";
  if (!c.force.profile_file.empty() &&
      (step_key || key == "force.events" || key == "force.ramp" ||
       key.rfind("force.oscillation.", 0) == 0)) {
    return false;
  }
  if (!c.force.events.empty() && step_key) return false;
  if (key == "reference.amplitude" || key == "reference.phase" || key == "reference.frequency") {
    return c.reference.path == ReferenceOptions::Path::kSinusoid;
  }
  if (key == "reference.profile") return c.reference.path == ReferenceOptions::Path::kProfile;
  return true;
}

/// The value of every key (all keys, or only those the config uses), as YAML
/// nodes, in file order.
std::vector<std::pair<const KeySpec*, YAML::Node>> Serialize(Resolved r, bool all_keys) {
  const PointPath path = r.config.force.point.kind == ForcePointPath::Kind::kFixed
                             ? PointPath::kFixed
                             : PointPath::kCircle;
  std::vector<std::pair<const KeySpec*, YAML::Node>> out;
  for (const KeySpec& spec : KeyTable()) {
    if (!all_keys && spec.applies != PointPath::kAny && spec.applies != path) continue;
    if (!all_keys && !UsedByConfig(spec.key, r.config)) continue;
    out.emplace_back(&spec, SerializeValue(spec, r));
  }
  return out;
}

std::vector<std::string> SplitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t dot; (dot = key.find('.', start)) != std::string::npos; start = dot + 1) {
    parts.push_back(key.substr(start, dot - start));
  }
  parts.push_back(key.substr(start));
  return parts;
}

/// Block maps, flow sequences: one line per leaf.
std::string EmitResolved(const Resolved& r) {
  YAML::Emitter em;
  em << YAML::LowerNull << YAML::BeginMap;
  std::vector<std::string> open;
  for (const auto& [spec, node] : Serialize(r, false)) {
    std::vector<std::string> parts = SplitKey(spec->key);
    const std::string leaf = parts.back();
    parts.pop_back();
    std::size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common]) ++common;
    for (; open.size() > common; open.pop_back()) em << YAML::EndMap;
    for (std::size_t i = common; i < parts.size(); ++i) {
      em << YAML::Key << parts[i] << YAML::Value << YAML::BeginMap;
      open.push_back(parts[i]);
    }
    em << YAML::Key << leaf << YAML::Value << node;
  }
  for (; !open.empty(); open.pop_back()) em << YAML::EndMap;
  em << YAML::EndMap;
  return std::string(em.c_str()) + "\n";
}

std::string EmitFlow(const YAML::Node& node) {
  YAML::Emitter em;
  em << YAML::LowerNull << YAML::Flow << node;
  return em.c_str();
}

// ---------------------------------------------------------------------------
// The document: top-level layer, runs, sweep axes.

struct RunLayer {
  std::string name;
  Location name_location;  // of the name's value
  Location location;       // of the run's map
  Layer layer;
};

struct SweepAxis {
  std::string key;
  Location key_location;  // of the key, or of the value for a --set without a key node
  YAML::Node values;
  SourcePtr source;  // of the values
};

struct Document {
  SourcePtr source;
  Location location;  // of the document's map (0:0 for an empty spec)
  Layer top;
  bool has_runs = false;
  Location runs_location;  // of the runs: sequence
  std::vector<RunLayer> runs;
  std::vector<SweepAxis> sweep;
};

void CheckRunName(const std::string& name, const Location& loc, const std::string& key) {
  if (name.empty()) Fail(loc, key, "must not be empty");
  // Fuzz fix: yaml-cpp writes control characters unquoted, so the resolved
  // YAML of `name: "step\r\r"` read back as another name (and a name is also
  // an HDF5 group and a file name, and goes into one-line error messages).
  if (std::any_of(name.begin(), name.end(), [](unsigned char c) { return c < 0x20 || c == 0x7f; }))
    Fail(loc, key, "must not contain control characters");
  if (name.find('/') != std::string::npos)
    Fail(loc, key, "must not contain '/', got '" + name + "'");
}

/// The axes of a `sweep:` map (replacing any earlier ones).
std::vector<SweepAxis> ReadSweep(const YAML::Node& node, const Location& where,
                                 const SourcePtr& source) {
  std::vector<SweepAxis> axes;
  if (node.IsNull()) return axes;
  if (!node.IsMap()) {
    Fail(where, "sweep", "expected a map of dotted keys to lists of values, got " + Describe(node));
  }
  CheckMapKeys(node, "sweep", *source);
  for (auto it = node.begin(); it != node.end(); ++it) {
    axes.push_back({it->first.Scalar(), LocationOf(it->first, *source), it->second, source});
  }
  return axes;
}

RunLayer ReadRun(const YAML::Node& node, int index, const SourcePtr& source) {
  const std::string where = "runs[" + std::to_string(index) + "]";
  if (!node.IsMap()) {
    Fail(LocationOf(node, *source), where, "expected a map with a name, got " + Describe(node));
  }
  CheckMapKeys(node, where, *source);
  RunLayer run;
  run.location = LocationOf(node, *source);
  bool has_name = false;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key == "name") {
      run.name_location = LocationOf(it->second.IsNull() ? it->first : it->second, *source);
      if (!it->second.IsScalar()) {
        Fail(run.name_location, where + ".name", "expected a string, got " + Describe(it->second));
      }
      run.name = it->second.Scalar();
      has_name = true;
      CheckRunName(run.name, run.name_location, where + ".name");
    } else if (key == "runs" || key == "sweep") {
      Fail(LocationOf(it->first, *source), where + "." + key, "not allowed inside a run");
    } else if (!FindLeaf(key) && !IsMapKey(key)) {
      FailUnknownKey(LocationOf(it->first, *source), key, false);
    } else {
      Layer flat;
      Flatten(it->second, &it->first, key, source, flat);
      Merge(run.layer, flat);
    }
  }
  if (!has_name) Fail(run.location, where + ".name", "every run needs a name");
  return run;
}

/// Records where each document of a stream and its root node start.
class DocumentCounter : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;  // of each document
  std::vector<YAML::Mark> roots;   // of each document's root node

  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    Node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    Node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    Node(mark);
  }
  void OnMapEnd() override {}

 private:
  void Node(const YAML::Mark& mark) {
    if (roots.size() < starts.size()) roots.push_back(mark);
  }
};

Document ReadDocument(const std::string& text, const std::string& file) {
  Document doc;
  doc.source = std::make_shared<Source>(Source{file, false, 0, ""});
  doc.location = Location{file, 0, 0, ""};
  // Fuzz fix: YAML::LoadAll loops forever, adding a null document per turn
  // until memory runs out, on a token that cannot start a node (a stray ',':
  // yaml-cpp issue #1040, fixed upstream after 0.8.0): the parser reports a
  // document without consuming the token. So the documents are counted here,
  // a document starting where the previous one did is reported as malformed,
  // and the first is loaded with YAML::Load (which parses one document).
  DocumentCounter counter;
  std::vector<YAML::Node> documents;  // the first, when it is the only one
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(counter)) {
      const std::vector<YAML::Mark>& starts = counter.starts;
      if (starts.size() > 1 && starts.back().pos == starts[starts.size() - 2].pos) {
        throw SpecError(file, starts.back().line + 1, starts.back().column + 1, "",
                        "malformed YAML: unexpected character");
      }
    }
    if (counter.starts.size() == 1) documents.push_back(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    const int column = e.mark.is_null() ? 0 : e.mark.column + 1;
    if (const auto d = DiagnoseYamlError(text, line, column, YamlMessage(e))) {
      throw SpecError(file, d->line, d->column, d->key, d->message);  // a tab, an open flow
    }
    throw SpecError(file, line, column, "", "malformed YAML: " + YamlMessage(e));
  }
  if (counter.starts.size() > 1) {
    const YAML::Mark& second = counter.roots.size() > 1 ? counter.roots[1] : counter.starts[1];
    Fail(Location{file, second.line + 1, second.column + 1, ""}, "",
         "expected one YAML document, got " + std::to_string(counter.starts.size()));
  }
  if (documents.empty() || documents[0].IsNull()) return doc;  // an empty spec: all defaults
  const YAML::Node& root = documents[0];
  doc.location = LocationOf(root, *doc.source);
  if (!root.IsMap()) Fail(doc.location, "", "expected a map of keys, got " + Describe(root));
  CheckMapKeys(root, "", *doc.source);
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key == "runs") {
      doc.runs_location = LocationOf(it->second.IsNull() ? it->first : it->second, *doc.source);
      if (it->second.IsNull()) continue;
      if (!it->second.IsSequence()) {
        Fail(doc.runs_location, "runs", "expected a sequence of runs, got " + Describe(it->second));
      }
      doc.has_runs = true;
      for (std::size_t i = 0; i < it->second.size(); ++i) {
        doc.runs.push_back(ReadRun(it->second[i], static_cast<int>(i), doc.source));
      }
    } else if (key == "sweep") {
      doc.sweep = ReadSweep(it->second,
                            LocationOf(it->second.IsNull() ? it->first : it->second, *doc.source),
                            doc.source);
    } else if (!FindLeaf(key) && !IsMapKey(key)) {
      FailUnknownKey(LocationOf(it->first, *doc.source), key, true);
    } else {
      Layer flat;
      Flatten(it->second, &it->first, key, doc.source, flat);
      Merge(doc.top, flat);
    }
  }
  return doc;
}

// ---------------------------------------------------------------------------
// --set KEY=VALUE: edits the document before runs are merged, so a top-level
// KEY reaches every run that does not override it.

void ApplyOverride(const std::string& argument, Document& doc) {
  auto fail_at = [&argument](int column, const std::string& key, const std::string& message) {
    throw SpecError("--set", 0, column, key, message + " (in --set '" + argument + "')");
  };
  const std::size_t eq = argument.find('=');
  if (eq == std::string::npos) fail_at(0, "", "malformed override: expected KEY=VALUE");
  const std::string key = argument.substr(0, eq);
  if (key.empty()) fail_at(1, "", "malformed override: empty KEY before '='");
  const auto source =
      std::make_shared<Source>(Source{"--set", true, static_cast<int>(eq + 1), argument});
  const int value_column = static_cast<int>(eq + 2);
  std::vector<YAML::Node> parsed;
  try {
    parsed.push_back(YAML::Load(argument.substr(eq + 1)));
  } catch (const YAML::Exception& e) {
    fail_at(value_column + (e.mark.is_null() ? 0 : e.mark.column), key,
            "malformed YAML value: " + YamlMessage(e));
  }
  const YAML::Node& value = parsed[0];
  const Location value_location = LocationOf(value, *source);

  if (key == "sweep") {
    doc.sweep = ReadSweep(value, value_location, source);
    return;
  }
  if (key.rfind("sweep.", 0) == 0) {
    // Replace the axis in place (or append it); the vector is rebuilt, since
    // assigning an axis would write through its YAML node.
    const SweepAxis axis{key.substr(6), value_location, value, source};
    std::vector<SweepAxis> axes;
    bool replaced = false;
    for (const SweepAxis& a : doc.sweep) {
      if (a.key == axis.key) {
        axes.push_back(axis);
        replaced = true;
      } else {
        axes.push_back(a);
      }
    }
    if (!replaced) axes.push_back(axis);
    doc.sweep.swap(axes);
    return;
  }
  if (key == "runs" || key.rfind("runs.", 0) == 0) {
    const std::string rest = key.size() > 5 ? key.substr(5) : "";
    // A run by name (the longest name followed by '.'), else by index.
    RunLayer* run = nullptr;
    std::string path;
    for (RunLayer& r : doc.runs) {
      if (rest.rfind(r.name + ".", 0) == 0 && (!run || r.name.size() > run->name.size())) {
        run = &r;
        path = rest.substr(r.name.size() + 1);
      }
    }
    const std::string selector = run ? run->name : rest.substr(0, rest.find('.'));
    if (!run && !selector.empty() &&
        selector.find_first_not_of("0123456789") == std::string::npos) {
      // Fuzz fix: std::stoul threw std::out_of_range for an index beyond
      // size_t; from_chars leaves `index` at its maximum then (out of range).
      std::size_t index = std::numeric_limits<std::size_t>::max();
      std::from_chars(selector.data(), selector.data() + selector.size(), index);
      if (index >= doc.runs.size()) {
        fail_at(1, key,
                "run index " + selector + " out of range: " +
                    (doc.runs.empty() ? std::string("the spec has no runs:")
                                      : "the spec has " + std::to_string(doc.runs.size()) + " run" +
                                            (doc.runs.size() == 1 ? "" : "s")));
      }
      run = &doc.runs[index];
      path = rest.size() > selector.size() ? rest.substr(selector.size() + 1) : "";
    }
    if (!run) {
      if (selector.empty()) fail_at(1, key, "expected runs.<index or name>.<key>");
      std::string names;
      for (const RunLayer& r : doc.runs) names += (names.empty() ? "'" : ", '") + r.name + "'";
      fail_at(1, key,
              "no run named '" + selector + "'" +
                  (doc.runs.empty() ? std::string("; the spec has no runs:")
                                    : "; the runs are " + names));
    }
    if (path.empty()) fail_at(1, key, "expected runs.<index or name>.<key>");
    if (path == "name") {
      if (!value.IsScalar())
        fail_at(value_column, key, "expected a string, got " + Describe(value));
      CheckRunName(value.Scalar(), value_location, key);
      run->name = value.Scalar();
      run->name_location = value_location;
      return;
    }
    if (!FindLeaf(path) && !IsMapKey(path)) {
      fail_at(1, key,
              "unknown key; did you mean 'runs." + selector + "." + Suggest(path, false) + "'?");
    }
    Layer flat;
    Flatten(value, nullptr, path, source, flat);
    Merge(run->layer, flat);
    return;
  }
  if (!FindLeaf(key) && !IsMapKey(key)) {
    fail_at(1, key, "unknown key; did you mean '" + Suggest(key, true) + "'?");
  }
  Layer flat;
  Flatten(value, nullptr, key, source, flat);
  Merge(doc.top, flat);
}

// ---------------------------------------------------------------------------
// Validation: InvalidParameter::field() → the line that set it.

/// When a field's own key was not given, the key whose value most likely
/// caused the failure.
const std::map<std::string, std::string>& RelatedKeys() {
  static const std::map<std::string, std::string> related{
      {"force.off", "force.on"},
      {"sample_period", "duration"},
  };
  return related;
}

Location LocateField(const std::string& field, const Layer& leaves, const Location& fallback) {
  std::string key = field;
  int index = -1;
  if (const auto open = key.find('['); open != std::string::npos && key.back() == ']') {
    index = std::atoi(key.substr(open + 1).c_str());
    key = key.substr(0, open);
  }
  if (const auto it = leaves.find(key); it != leaves.end()) {
    const Leaf& leaf = it->second;
    if (index >= 0 && leaf.value.IsSequence() && index < static_cast<int>(leaf.value.size())) {
      return LocationOf(leaf.value[index], *leaf.source);
    }
    return LocationOf(leaf);
  }
  // A field inside a leaf's value ("force.events.1.on"): the node it names.
  for (auto dot = key.rfind('.'); dot != std::string::npos && dot > 0;
       dot = key.rfind('.', dot - 1)) {
    const auto it = leaves.find(key.substr(0, dot));
    if (it == leaves.end()) continue;
    YAML::Node node = it->second.value;  // a handle, only ever read below
    for (const std::string& part : SplitKey(key.substr(dot + 1))) {
      if (node.IsSequence() && part.find_first_not_of("0123456789") == std::string::npos &&
          std::stoul(part) < node.size()) {
        node.reset(node[std::stoul(part)]);
      } else if (node.IsMap() && std::as_const(node)[part]) {
        node.reset(std::as_const(node)[part]);
      } else {
        break;
      }
    }
    return LocationOf(node, *it->second.source);
  }
  if (const auto rel = RelatedKeys().find(key); rel != RelatedKeys().end()) {
    if (const auto it = leaves.find(rel->second); it != leaves.end()) return LocationOf(it->second);
  }
  // A key inside the field ("platform" for a non-finite pose), else a key
  // beside it (a degenerate platform.home from the joint angles).
  for (const std::string& map : {key, key.substr(0, std::min(key.size(), key.rfind('.')))}) {
    for (const auto& [k, leaf] : leaves) {
      if (k.rfind(map + ".", 0) == 0) return LocationOf(leaf);
    }
  }
  return fallback;
}

/// Keys that contradict each other (doc/model.md "Force profiles, initial
/// state, reference trajectories"): the step's keys beside force.events or
/// force.profile, a reference key of another path.
void CheckKeyCombinations(const Resolved& r, const Layer& leaves, const Location& fallback,
                          const std::string& context) {
  auto fail = [&](const std::string& key, const std::string& message) {
    Location loc = LocateField(key, leaves, fallback);
    loc.suffix = context + loc.suffix;
    Fail(loc, key, message);
  };
  for (const auto& [key, leaf] : leaves) {
    if (UsedByConfig(key, r.config)) continue;
    if (key.rfind("reference.", 0) == 0) {
      const KeySpec& path_spec = *FindLeaf("reference.path");
      fail(key, "applies only to reference.path: " +
                    std::string(key == "reference.profile" ? "profile" : "sinusoid") +
                    ", but the path is " + path_spec.choices[path_spec.get_choice(r)]);
    }
    fail(key, r.config.force.profile_file.empty()
                  ? "not used with force.events (give each event its own vector, on and off)"
                  : "not used with force.profile (the CSV file is the whole force)");
  }
  if (r.config.reference.path == ReferenceOptions::Path::kProfile &&
      r.config.reference.profile_file.empty()) {
    fail("reference.path", "profile needs reference.profile: FILE.csv");
  }
}

/// The CSV files of force.profile and reference.profile, read once per
/// resolved path.
using ProfileCache = std::map<std::string, std::shared_ptr<const CsvTable>>;

std::shared_ptr<const CsvTable> ReadProfile(const std::string& key, const std::string& file,
                                            const std::vector<std::string>& columns,
                                            const Layer& leaves, const std::string& spec_file,
                                            ProfileCache& cache) {
  std::filesystem::path path(file);
  if (path.is_relative()) path = std::filesystem::path(spec_file).parent_path() / path;
  const std::string resolved = path.lexically_normal().string();
  if (const auto it = cache.find(key + "\n" + resolved); it != cache.end()) return it->second;
  try {
    auto table = std::make_shared<const CsvTable>(ReadNumericCsv(resolved, columns));
    cache.emplace(key + "\n" + resolved, table);
    return table;
  } catch (const CsvError& e) {
    if (e.line() == 0) {  // unreadable: point at the key that names the file
      Fail(LocationOf(leaves.at(key)), key, "'" + resolved + "': " + e.reason());
    }
    throw SpecError(e.file(), e.line(), e.column(), key,
                    (e.column_name().empty() ? "" : "column " + e.column_name() + ": ") +
                        e.reason());
  }
}

std::string Fnv1a(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(hash));
  return buf;
}

/// Reads the run's profile files into its config; returns a digest of their
/// contents for the experiment hash ("" when there are none).
std::string LoadProfiles(Resolved& r, const Layer& leaves, const std::string& spec_file,
                         ProfileCache& cache) {
  std::string digest;
  ForceProfile& force = r.config.force;
  if (!force.profile_file.empty()) {
    const auto csv = ReadProfile("force.profile", force.profile_file,
                                 {"t", "fx", "fy", "fz", "rx", "ry", "rz"}, leaves, spec_file,
                                 cache);
    auto table = std::make_shared<ForceTable>();
    for (const std::vector<double>& row : csv->rows) {
      table->t.push_back(row[0]);
      table->f.emplace_back(row[1], row[2], row[3]);
      table->r.emplace_back(row[4], row[5], row[6]);
    }
    force.profile = table;
    digest += "force.profile " + Fnv1a(csv->content) + "\n";
  }
  ReferenceOptions& reference = r.config.reference;
  if (!reference.profile_file.empty() && reference.path == ReferenceOptions::Path::kProfile) {
    const auto csv =
        ReadProfile("reference.profile", reference.profile_file,
                    {"t", "x", "y", "z", "theta_x", "theta_y", "theta_z"}, leaves, spec_file, cache);
    auto table = std::make_shared<PoseTable>();
    for (const std::vector<double>& row : csv->rows) {
      table->t.push_back(row[0]);
      Vector6d q;
      q << row[1], row[2], row[3], row[4], row[5], row[6];
      table->q.push_back(q);
    }
    reference.profile = table;
    digest += "reference.profile " + Fnv1a(csv->content) + "\n";
  }
  return digest;
}

/// Validates a resolved run; throws SpecError at the line of the bad value.
void ValidateRun(const Resolved& r, const Layer& leaves, const Location& fallback,
                 const std::string& context) {
  auto fail = [&](const std::string& field, const std::string& message) {
    Location loc = LocateField(field, leaves, fallback);
    loc.suffix = context + loc.suffix;
    Fail(loc, field, message);
  };
  CheckKeyCombinations(r, leaves, fallback, context);
  try {
    r.config.Validate();
    const PlatformModel model(r.config.platform);  // also checks the legs at the home pose
    if (const std::string problem = HomeConditioningProblem(model); !problem.empty()) {
      // The joint angles given, else the home pose.
      const char* field = leaves.count("platform.base_angles_deg") ? "platform.base_angles_deg"
                          : leaves.count("platform.platform_angles_deg")
                              ? "platform.platform_angles_deg"
                              : "platform.home";
      throw InvalidParameter(field, problem);
    }
    if (r.config.controller.kind == ControllerOptions::Kind::kLqr) {
      // The LQR design can fail only through its weights (checked above) or
      // its accuracy: build it now, so that a failure is bad input.
      try {
        const LinearController controller(PlatformModel(r.config.DesignPlatform()),
                                          r.config.controller);
      } catch (const std::runtime_error& e) {
        throw InvalidParameter("controller.lqr.state_weights", e.what());
      }
    }
  } catch (const InvalidParameter& e) {
    std::string message = e.what();
    const std::string prefix = e.field() + ": ";
    if (message.rfind(prefix, 0) == 0) message = message.substr(prefix.size());
    fail(e.field(), message);
  }
  if (r.output_every < 1) {
    fail("output.every", "must be a positive integer, got " + std::to_string(r.output_every));
  }
}

// ---------------------------------------------------------------------------
// Sweep grid.

// Fuzz fix: every run of a spec is resolved (and kept in memory) up front,
// so `seed: {count: 1000000000}` or a few long axes hung the loader and
// exhausted memory. A spec holds at most kMaxRuns runs (runs × grid points).
constexpr std::size_t kMaxRuns = 100000;

struct Axis {
  std::string key;
  std::vector<Layer> points;       // one layer per value
  std::vector<std::string> texts;  // the values as YAML
};

std::vector<Axis> ExpandAxes(const std::vector<SweepAxis>& sweep, const Resolved& base) {
  std::vector<Axis> axes;
  for (const SweepAxis& s : sweep) {
    const std::string dotted = "sweep." + s.key;
    if (s.key == "name" || s.key == "runs" || s.key == "sweep") {
      Fail(s.key_location, dotted, "'" + s.key + "' cannot be swept");
    }
    if (!FindLeaf(s.key) && !IsMapKey(s.key)) {
      Fail(s.key_location, dotted, "unknown key; did you mean '" + Suggest(s.key, false) + "'?");
    }
    Axis axis;
    axis.key = s.key;
    const Location values_location =
        s.values.IsNull() ? s.key_location : LocationOf(s.values, *s.source);
    if (s.key == "seed" && s.values.IsMap()) {
      CheckMapKeys(s.values, dotted, *s.source);
      const YAML::Node count = s.values["count"];
      if (s.values.size() != 1 || !count.IsDefined()) {
        Fail(values_location, dotted, "expected a list of seeds or {count: N}");
      }
      const Location count_location = LocationOf(count, *s.source);
      const long long n = DecodeInteger(count, dotted + ".count", count_location);
      if (n > static_cast<long long>(kMaxRuns))
        Fail(count_location, dotted + ".count",
             "at most " + std::to_string(kMaxRuns) + " runs per spec, got " + count.Scalar());
      if (n < 1)
        Fail(count_location, dotted + ".count",
             "must be a positive integer, got " + count.Scalar());
      for (long long i = 0; i < n; ++i) {
        const std::string seed = std::to_string(base.config.seed + static_cast<std::uint64_t>(i));
        Layer point;
        Put(point, "seed", Leaf{YAML::Node(seed), count, s.source});
        axis.points.push_back(point);
        axis.texts.push_back(seed);
      }
    } else {
      if (!s.values.IsSequence() || s.values.size() == 0) {
        Fail(values_location, dotted,
             "expected a non-empty sequence of values" +
                 std::string(s.key == "seed" ? " or {count: N}" : "") + ", got " +
                 (s.values.IsSequence() ? "an empty sequence" : Describe(s.values)));
      }
      for (std::size_t i = 0; i < s.values.size(); ++i) {
        Layer point;
        Flatten(s.values[i], nullptr, s.key, s.source, point);
        axis.points.push_back(point);
        axis.texts.push_back(EmitFlow(s.values[i]));
      }
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

ExperimentSpec Resolve(const Document& doc) {
  ExperimentSpec spec;
  spec.source = doc.source->file;
  spec.name = Decode(doc.top).name;
  if (const auto it = doc.top.find("name"); it != doc.top.end()) {
    CheckRunName(spec.name, LocationOf(it->second), "name");
  }
  // Run names must be unique (checked after --set renames).
  for (std::size_t i = 0; i < doc.runs.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (doc.runs[i].name == doc.runs[j].name) {
        Fail(
            doc.runs[i].name_location, "runs[" + std::to_string(i) + "].name",
            "duplicate run name '" + doc.runs[i].name + "' (also runs[" + std::to_string(j) + "])");
      }
    }
  }
  if (doc.has_runs && doc.runs.empty())
    Fail(doc.runs_location, "runs", "expected at least one run");

  struct BaseRun {
    std::string name;
    Layer leaves;
    Location location;
  };
  std::vector<BaseRun> bases;
  if (doc.runs.empty()) {
    bases.push_back({spec.name, doc.top, doc.location});
  } else {
    for (const RunLayer& run : doc.runs) {
      BaseRun b{run.name, doc.top, run.location};
      Merge(b.leaves, run.layer);
      bases.push_back(std::move(b));
    }
  }
  const bool named_runs = doc.has_runs || !doc.sweep.empty();
  spec.is_sweep = !doc.sweep.empty();
  for (const SweepAxis& s : doc.sweep) spec.sweep_keys.push_back(s.key);

  ProfileCache profiles;
  for (const BaseRun& base : bases) {
    Resolved base_resolved = Decode(base.leaves);
    if (!spec.is_sweep) {
      const std::string inputs = LoadProfiles(base_resolved, base.leaves, spec.source, profiles);
      ValidateRun(base_resolved, base.leaves, base.location,
                  named_runs ? " (run '" + base.name + "')" : "");
      RunSpec run;
      run.input_digest = inputs;
      run.name = base.name;
      run.config = base_resolved.config;
      run.output_every = base_resolved.output_every;
      run.resolved_yaml = EmitResolved(base_resolved);
      spec.runs.push_back(std::move(run));
      continue;
    }
    const std::vector<Axis> axes = ExpandAxes(doc.sweep, base_resolved);
    std::size_t total = 1;
    for (std::size_t k = 0; k < axes.size(); ++k) {
      total *= axes[k].points.size();  // total <= kMaxRuns before: no overflow
      if (total > kMaxRuns / bases.size()) {  // every base run has the same grid
        Fail(doc.sweep[k].key_location, "sweep." + axes[k].key,
             "too many runs: at most " + std::to_string(kMaxRuns) +
                 " per spec (runs × sweep points)");
      }
    }
    for (std::size_t index = 0; index < total; ++index) {
      // Mixed radix, last key fastest.
      std::vector<std::size_t> digit(axes.size());
      std::size_t rest = index;
      for (std::size_t k = axes.size(); k-- > 0;) {
        digit[k] = rest % axes[k].points.size();
        rest /= axes[k].points.size();
      }
      RunSpec run;
      run.name = base.name + "/" + std::to_string(index);
      run.base_run = base.name;
      run.sweep_index = static_cast<int>(index);
      Layer leaves = base.leaves;
      for (std::size_t k = 0; k < axes.size(); ++k) {
        Merge(leaves, axes[k].points[digit[k]]);
        run.swept_values.emplace_back(axes[k].key, axes[k].texts[digit[k]]);
      }
      Resolved resolved = Decode(leaves);
      run.input_digest = LoadProfiles(resolved, leaves, spec.source, profiles);
      ValidateRun(resolved, leaves, base.location, " (run '" + run.name + "')");
      run.config = resolved.config;
      run.output_every = resolved.output_every;
      run.resolved_yaml = EmitResolved(resolved);
      spec.runs.push_back(std::move(run));
    }
  }
  return spec;
}

// Whether `key` (dotted) and a layer's key `k` set overlapping values.
bool Overlaps(const std::string& key, const std::string& k) {
  return k == key || k.rfind(key + ".", 0) == 0 || key.rfind(k + ".", 0) == 0;
}

// A warning when the top-level --set `argument` changes nothing because
// every sweep point or every run sets the key itself; else empty.
std::string OverriddenEverywhere(const Document& doc, const std::string& argument) {
  const std::string key = argument.substr(0, argument.find('='));
  if (key == "name" || key == "runs" || key.rfind("runs.", 0) == 0 || key == "sweep" ||
      key.rfind("sweep.", 0) == 0) {
    return "";
  }
  const std::string head = "--set " + argument + " changes nothing: ";
  for (const SweepAxis& axis : doc.sweep) {
    if (Overlaps(key, axis.key)) {
      return head + "every sweep point sets " + axis.key + " (sweep." + axis.key +
             "); use --set sweep." + axis.key + "=[…] instead";
    }
  }
  if (doc.runs.empty()) return "";
  for (const RunLayer& run : doc.runs) {
    if (std::none_of(run.layer.begin(), run.layer.end(),
                     [&](const auto& leaf) { return Overlaps(key, leaf.first); })) {
      return "";
    }
  }
  return head + "every run sets " + key + " itself; use --set runs.<name>." + key +
         "=… for one run";
}

}  // namespace

SpecError::SpecError(std::string file, int line, int column, std::string key,
                     const std::string& message)
    : std::runtime_error(FormatSpecError(file, line, column, key, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)) {}

namespace {

// ParseExperimentSpec; a spec without `name` is named `default_name` when
// that is not empty (LoadExperimentSpec: the file's name without extension).
ExperimentSpec Parse(const std::string& yaml_text, const std::string& source,
                     const std::vector<std::string>& overrides, const std::string& default_name) {
  Document doc = ReadDocument(yaml_text, source);
  if (!default_name.empty() && doc.top.find("name") == doc.top.end()) {
    Put(doc.top, "name", Leaf{YAML::Node(default_name), YAML::Node(), doc.source});
  }
  for (const std::string& argument : overrides) ApplyOverride(argument, doc);
  ExperimentSpec spec = Resolve(doc);
  for (const std::string& argument : overrides) {
    const std::string warning = OverriddenEverywhere(doc, argument);
    if (!warning.empty()) spec.warnings.push_back(warning);
  }
  return spec;
}

}  // namespace

ExperimentSpec ParseExperimentSpec(const std::string& yaml_text, const std::string& source,
                                   const std::vector<std::string>& overrides) {
  return Parse(yaml_text, source, overrides, "");
}

ExperimentSpec LoadExperimentSpec(const std::string& path,
                                  const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw SpecError(path, 0, 0, "", "cannot read the spec: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw SpecError(path, 0, 0, "", std::string("cannot read the spec: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SpecError(path, 0, 0, "", "cannot read the spec: read error");
  return Parse(text.str(), path, overrides, std::filesystem::path(path).stem().string());
}

std::vector<SpecKeyDoc> DocumentSpecKeys() {
  std::vector<SpecKeyDoc> docs;
  for (const auto& [spec, node] : Serialize(Resolved{}, true)) {
    docs.push_back({spec->key, EmitFlow(node), spec->unit, spec->meaning});
  }
  docs.push_back({"runs", "[]", "",
                  "optional list of runs: each a unique `name` (no '/') plus overrides of any "
                  "key above, deep-merged over the top-level keys"});
  docs.push_back({"sweep", "{}", "",
                  "optional grid: dotted key → list of values (seed also {count: N}: the run's "
                  "seed + 0..N−1); every point of every run becomes run <run>/<index>, last key "
                  "fastest"});
  return docs;
}

}  // namespace stewart
