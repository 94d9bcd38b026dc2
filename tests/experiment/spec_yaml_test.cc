// The YAML experiment spec (experiment/spec.h): defaults, each key, runs,
// --set overrides, sweeps, the resolved-YAML round trip and a catalogue of
// bad inputs with their file:line:column messages (one parameterised test,
// instantiated per kind of mistake).
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "stewart/experiment/spec.h"
#include "stewart/experiment/spec/key_table.h"
#include "stewart/experiment/spec/serialise.h"

namespace stewart {
namespace {

// Every comparison of config values below is exact: the spec parser reads
// decimal text with from_chars (correctly rounded) and the resolved YAML
// writes the shortest text that reads back to the same double, so no value
// may change by even one ulp on the way through.

using Fields = std::vector<std::pair<std::string, double>>;

/// Every field of a config as (name, value), for whole-config comparisons
/// whose failures name the differing field.
Fields ConfigFields(const ScenarioConfig& c) {
  Fields f;
  auto add = [&f](const std::string& name, double v) { f.emplace_back(name, v); };
  auto add_n = [&add](const std::string& name, const double* v, int n) {
    for (int i = 0; i < n; ++i) add(name + "[" + std::to_string(i) + "]", v[i]);
  };
  add("duration", c.duration);
  add("sample_period", c.sample_period);
  add("seed", static_cast<double>(c.seed));
  add("steady_from", c.steady_from);
  add("platform.base_radius", c.platform.base_radius);
  add("platform.platform_radius", c.platform.platform_radius);
  add_n("platform.base_angles_deg", c.platform.base_angles_deg.data(), 6);
  add_n("platform.platform_angles_deg", c.platform.platform_angles_deg.data(), 6);
  add_n("platform.home", c.platform.home.data(), 6);
  add("platform.mass", c.platform.mass);
  add_n("platform.inertia", c.platform.inertia.data(), 3);
  add("platform.gravity", c.platform.gravity);
  add("plant.method", static_cast<double>(c.plant.method));
  add("plant.initial_step", static_cast<double>(c.plant.initial_step));
  add("plant.rtol", c.plant.rtol);
  add("plant.atol", c.plant.atol);
  add("plant.max_steps", c.plant.max_steps);
  add_n("controller.poles", c.controller.poles.data(), 2);
  add("controller.feedforward", c.controller.feedforward);
  const NoiseStd* groups[] = {&c.estimator.process_std, &c.estimator.initial_std};
  const char* group_names[] = {"process_std", "initial_std"};
  for (int g = 0; g < 2; ++g) {
    const std::string p = std::string("estimator.") + group_names[g] + ".";
    add(p + "position", groups[g]->position);
    add(p + "angle", groups[g]->angle);
    add(p + "velocity", groups[g]->velocity);
    add(p + "angular_velocity", groups[g]->angular_velocity);
    add(p + "force", groups[g]->force);
    add(p + "point", groups[g]->point);
  }
  add("estimator.prediction_substeps", c.estimator.prediction_substeps);
  add("sensors.leg_length_std", c.sensors.leg_length_std);
  add("sensors.point_std", c.sensors.point_std);
  add_n("force.vector", c.force.vector.data(), 3);
  add("force.on", c.force.on);
  add("force.off", c.force.off);
  add("force.point.kind", static_cast<double>(c.force.point.kind));
  add_n("force.point.position", c.force.point.position.data(), 3);
  add("force.point.radius", c.force.point.radius);
  add("force.point.period", c.force.point.period);
  add("force.point.phase", c.force.point.phase);
  return f;
}

ExperimentSpec Parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return ParseExperimentSpec(text, "spec.yaml", overrides);
}

/// The single run of a spec without runs: or sweep:.
RunSpec ParseOne(const std::string& text, const std::vector<std::string>& overrides = {}) {
  const ExperimentSpec spec = Parse(text, overrides);
  EXPECT_EQ(spec.runs.size(), 1u);
  return spec.runs.at(0);
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// The lines where two texts of equally many lines differ, as "old → new".
std::vector<std::string> ChangedLines(const std::string& a, const std::string& b) {
  const std::vector<std::string> la = Lines(a), lb = Lines(b);
  EXPECT_EQ(la.size(), lb.size());
  std::vector<std::string> changed;
  for (std::size_t i = 0; i < std::min(la.size(), lb.size()); ++i) {
    if (la[i] != lb[i]) changed.push_back(la[i] + " → " + lb[i]);
  }
  return changed;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------

TEST(SpecDefaults, EmptySpecIsOneRunOfTheStructDefaults) {
  const ExperimentSpec spec = Parse("");
  EXPECT_EQ(spec.name, "experiment");
  EXPECT_EQ(spec.source, "spec.yaml");
  EXPECT_FALSE(spec.is_sweep);
  EXPECT_TRUE(spec.sweep_keys.empty());
  ASSERT_EQ(spec.runs.size(), 1u);
  const RunSpec& run = spec.runs[0];
  EXPECT_EQ(run.name, "experiment");
  EXPECT_EQ(ConfigFields(run.config), ConfigFields(ScenarioConfig{}));
  EXPECT_EQ(run.output_every, RunSpec{}.output_every);
  EXPECT_TRUE(run.base_run.empty());
  EXPECT_EQ(run.sweep_index, -1);
  EXPECT_TRUE(run.swept_values.empty());
  // The sentinel "initial point std = the sensors' point_std" stays.
  EXPECT_LT(run.config.estimator.initial_std.point, 0);
  EXPECT_NE(run.resolved_yaml.find("    point: null\n"), std::string::npos) << run.resolved_yaml;
}

// The reference keys of the sinusoid and profile paths: like the circle's
// point keys, left out while the reference holds (the default).
bool IsSinusoidOrProfileKey(const std::string& key) {
  return key == "reference.amplitude" || key == "reference.phase" || key == "reference.frequency" ||
         key == "reference.profile";
}

TEST(SpecDefaults, DocumentedKeysAreCompleteAndTheirDefaultsAreTheStructs) {
  const std::vector<SpecKeyDoc> docs = DocumentSpecKeys();
  // Setting every documented leaf to its documented default (circle keys
  // excluded: the default path is fixed) must give the struct defaults.
  std::vector<std::string> overrides;
  for (const SpecKeyDoc& d : docs) {
    EXPECT_FALSE(d.meaning.empty()) << d.key;
    EXPECT_FALSE(d.default_value.empty()) << d.key;
    EXPECT_EQ(d.default_value.find('\n'), std::string::npos) << d.key;
    if (d.key == "runs" || d.key == "sweep") continue;
    if (d.key == "force.point.radius" || d.key == "force.point.period" ||
        d.key == "force.point.phase" || IsSinusoidOrProfileKey(d.key)) {
      continue;
    }
    overrides.push_back(d.key + "=" + d.default_value);
  }
  const RunSpec run = ParseOne("", overrides);
  EXPECT_EQ(ConfigFields(run.config), ConfigFields(ScenarioConfig{}));

  // File order: the documented keys are those of the resolved YAML, in its order.
  std::vector<std::string> leaves;
  std::vector<std::string> stack;
  for (const std::string& line : Lines(run.resolved_yaml)) {
    const std::size_t indent = line.find_first_not_of(' ') / 2;
    const std::string key = line.substr(indent * 2, line.find(':') - indent * 2);
    stack.resize(indent);
    std::string dotted;
    for (const std::string& s : stack) dotted += s + ".";
    if (line.back() == ':') {
      stack.push_back(key);
    } else {
      leaves.push_back(dotted + key);
    }
  }
  std::vector<std::string> documented;
  for (const SpecKeyDoc& d : docs) {
    if (d.key != "force.point.radius" && d.key != "force.point.period" &&
        d.key != "force.point.phase" && d.key != "runs" && d.key != "sweep" &&
        !IsSinusoidOrProfileKey(d.key)) {
      documented.push_back(d.key);
    }
  }
  EXPECT_EQ(documented, leaves);

  auto find = [&docs](const std::string& key) {
    for (const SpecKeyDoc& d : docs) {
      if (d.key == key) return d;
    }
    ADD_FAILURE() << "undocumented key " << key;
    return SpecKeyDoc{};
  };
  EXPECT_EQ(find("platform.mass").default_value, "1.5");
  EXPECT_EQ(find("platform.mass").unit, "kg");
  EXPECT_EQ(find("controller.poles").default_value, "[-2.0, -3.0]");
  EXPECT_EQ(find("plant.method").default_value, "adams");
  EXPECT_EQ(find("plant.initial_step").default_value, "small");
  EXPECT_EQ(find("force.off").default_value, "4.0");
  EXPECT_EQ(find("estimator.initial_std.point").default_value, "null");
  EXPECT_EQ(find("force.point.radius").default_value, "0.4");
  EXPECT_EQ(find("sensors.point_std").unit, "m");
  EXPECT_EQ(docs.back().key, "sweep");
}

// ---------------------------------------------------------------------------

struct KeyCase {
  std::string yaml;
  std::function<void(ScenarioConfig&, int& every)> expect;
};

TEST(SpecKeys, EachKeyOverridesOnlyItsField) {
  const std::vector<KeyCase> cases = {
      {"platform:\n  mass: 2.25\n", [](ScenarioConfig& c, int&) { c.platform.mass = 2.25; }},
      {"platform:\n  inertia: [0.3, 0.3, 0.5]\n",
       [](ScenarioConfig& c, int&) {
         c.platform.inertia = {0.3, 0.3, 0.5};
       }},
      {"platform: {home: [0.01, 0, 0.9, 0, 0.02, 0]}\n",
       [](ScenarioConfig& c, int&) { c.platform.home = {0.01, 0, 0.9, 0, 0.02, 0}; }},
      {"controller:\n  poles: [-4, -5.5]\n",
       [](ScenarioConfig& c, int&) {
         c.controller.poles = {-4, -5.5};
       }},
      {"controller: {feedforward: false}\n",
       [](ScenarioConfig& c, int&) { c.controller.feedforward = false; }},
      {"sensors:\n  point_std: 0.05\n",
       [](ScenarioConfig& c, int&) { c.sensors.point_std = 0.05; }},
      {"sensors: {leg_length_std: 0}\n",
       [](ScenarioConfig& c, int&) { c.sensors.leg_length_std = 0; }},
      {"force:\n  vector: [0, 0, -3.5]\n",
       [](ScenarioConfig& c, int&) { c.force.vector = Vector3d(0, 0, -3.5); }},
      {"force: {on: 1.25}\n", [](ScenarioConfig& c, int&) { c.force.on = 1.25; }},
      {"force: {off: 6}\n", [](ScenarioConfig& c, int&) { c.force.off = 6; }},
      {"force: {off: null}\n", [](ScenarioConfig& c, int&) { c.force.off = kInf; }},
      {"force: {off: .inf}\n", [](ScenarioConfig& c, int&) { c.force.off = kInf; }},
      {"force: {off: }\n", [](ScenarioConfig& c, int&) { c.force.off = kInf; }},
      {"force:\n  point: {position: [0, 0.2, 0.05]}\n",
       [](ScenarioConfig& c, int&) { c.force.point.position = Vector3d(0, 0.2, 0.05); }},
      {"force:\n  point: {path: circle, radius: 0.3, period: 1.5, phase: 0.5}\n",
       [](ScenarioConfig& c, int&) {
         c.force.point.kind = ForcePointPath::Kind::kCircle;
         c.force.point.radius = 0.3;
         c.force.point.period = 1.5;
         c.force.point.phase = 0.5;
       }},
      {"force:\n  point: {path: circle}\n",  // circle keys default, position ignored
       [](ScenarioConfig& c, int&) { c.force.point.kind = ForcePointPath::Kind::kCircle; }},
      {"plant:\n  method: adams\n",
       [](ScenarioConfig& c, int&) { c.plant.method = PlantOptions::Method::kAdams; }},
      {"plant:\n  initial_step: auto\n",
       [](ScenarioConfig& c, int&) { c.plant.initial_step = PlantOptions::InitialStep::kAuto; }},
      {"plant: {rtol: 1e-6, atol: 1.0e-9, max_steps: 5000}\n",
       [](ScenarioConfig& c, int&) {
         c.plant.rtol = 1e-6;
         c.plant.atol = 1e-9;
         c.plant.max_steps = 5000;
       }},
      {"output:\n  every: 10\n", [](ScenarioConfig&, int& every) { every = 10; }},
      {"seed: 42\n", [](ScenarioConfig& c, int&) { c.seed = 42; }},
      {"seed: 18446744073709551615\n",
       [](ScenarioConfig& c, int&) { c.seed = std::numeric_limits<std::uint64_t>::max(); }},
      {"duration: 3\nsample_period: 0.002\n",
       [](ScenarioConfig& c, int&) {
         c.duration = 3;
         c.sample_period = 0.002;
       }},
      {"metrics: {steady_from: 5}\n", [](ScenarioConfig& c, int&) { c.steady_from = 5; }},
      {"estimator:\n  process_std: {force: 1e-4}\n  initial_std:\n    point: 0.002\n"
       "  prediction_substeps: 4\n",
       [](ScenarioConfig& c, int&) {
         c.estimator.process_std.force = 1e-4;
         c.estimator.initial_std.point = 0.002;
         c.estimator.prediction_substeps = 4;
       }},
      {"estimator: {initial_std: {point: null}}\n", [](ScenarioConfig&, int&) {}},
      {"platform: {gravity: 0, base_radius: 0.7, platform_radius: 0.35}\n",
       [](ScenarioConfig& c, int&) {
         c.platform.gravity = 0;
         c.platform.base_radius = 0.7;
         c.platform.platform_radius = 0.35;
       }},
  };
  for (const KeyCase& k : cases) {
    SCOPED_TRACE(k.yaml);
    ScenarioConfig expected;
    int every = 1;
    k.expect(expected, every);
    const RunSpec run = ParseOne(k.yaml);
    EXPECT_EQ(ConfigFields(run.config), ConfigFields(expected));
    EXPECT_EQ(run.output_every, every);
  }
}

TEST(SpecKeys, NameNamesTheExperimentAndItsSingleRun) {
  const ExperimentSpec spec = Parse("name: step\n");
  EXPECT_EQ(spec.name, "step");
  ASSERT_EQ(spec.runs.size(), 1u);
  EXPECT_EQ(spec.runs[0].name, "step");
}

TEST(SpecKeys, CirclePointIsWrittenWithoutPositionAndOffInfinityAsInf) {
  const RunSpec run = ParseOne("force: {off: null, point: {path: circle, radius: 0.25}}\n");
  EXPECT_NE(run.resolved_yaml.find("  off: .inf\n"), std::string::npos) << run.resolved_yaml;
  EXPECT_NE(run.resolved_yaml.find("    radius: 0.25\n"), std::string::npos);
  EXPECT_EQ(run.resolved_yaml.find("position: ["), std::string::npos);
}

// ---------------------------------------------------------------------------

const char kRunsSpec[] = R"(name: ff
controller:
  poles: [-4, -6]
sensors: {point_std: 0.002}
force:
  point: {path: circle, radius: 0.3}
runs:
  - {name: without-feedforward, controller: {feedforward: false}}
  - {name: with-feedforward}
  - name: fixed-point
    force:
      point: {path: fixed, position: [0, 0, 0.1]}
    platform:
      home: [0, 0, 0.8, 0, 0, 0]
)";

TEST(SpecRuns, EachRunIsTheTopLevelDeepMergedWithItsOverrides) {
  const ExperimentSpec spec = Parse(kRunsSpec);
  EXPECT_EQ(spec.name, "ff");
  EXPECT_FALSE(spec.is_sweep);
  ASSERT_EQ(spec.runs.size(), 3u);
  EXPECT_EQ(spec.runs[0].name, "without-feedforward");
  EXPECT_EQ(spec.runs[1].name, "with-feedforward");
  EXPECT_EQ(spec.runs[2].name, "fixed-point");

  ScenarioConfig top;
  top.controller.poles = {-4, -6};
  top.sensors.point_std = 0.002;
  top.force.point.kind = ForcePointPath::Kind::kCircle;
  top.force.point.radius = 0.3;

  ScenarioConfig without = top;
  without.controller.feedforward = false;
  EXPECT_EQ(ConfigFields(spec.runs[0].config), ConfigFields(without));
  EXPECT_EQ(ConfigFields(spec.runs[1].config), ConfigFields(top));
  // A new path replaces the inherited point (the circle radius reverts to
  // its default); the home sequence replaces the default one as a whole.
  ScenarioConfig fixed = top;
  fixed.force.point = ForcePointPath{};
  fixed.force.point.position = Vector3d(0, 0, 0.1);
  fixed.platform.home = {0, 0, 0.8, 0, 0, 0};
  EXPECT_EQ(ConfigFields(spec.runs[2].config), ConfigFields(fixed));
  for (const RunSpec& run : spec.runs) {
    EXPECT_TRUE(run.base_run.empty());
    EXPECT_EQ(run.sweep_index, -1);
  }
}

// ---------------------------------------------------------------------------

TEST(SpecOverrides, SetChangesExactlyTheNamedValue) {
  const std::string base = ParseOne("name: step\n").resolved_yaml;
  struct Case {
    std::string set;
    std::string changed;
  };
  const std::vector<Case> cases = {
      {"sensors.point_std=0.05", "  point_std: 0.001 →   point_std: 0.05"},
      {"controller.feedforward=false", "  feedforward: true →   feedforward: false"},
      {"controller.poles=[-1, -2.5]", "  poles: [-2.0, -3.0] →   poles: [-1.0, -2.5]"},
      {"controller={poles: [-1, -2.5]}", "  poles: [-2.0, -3.0] →   poles: [-1.0, -2.5]"},
      {"force.off=", "  off: 4.0 →   off: .inf"},
      {"seed=7", "seed: 1 → seed: 7"},
      {"estimator.process_std.force=1e-3", "    force: 7.0e-5 →     force: 0.001"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.set);
    const std::string changed = ParseOne("name: step\n", {c.set}).resolved_yaml;
    EXPECT_EQ(ChangedLines(base, changed), std::vector<std::string>{c.changed});
  }
}

TEST(SpecOverrides, LaterOverridesWinAndPathChangesDropTheOldPointKeys) {
  const RunSpec run = ParseOne("force: {point: {position: [0, 0.1, 0]}}\n",
                               {"seed=2", "seed=3", "force.point.path=circle"});
  EXPECT_EQ(run.config.seed, 3u);
  EXPECT_EQ(run.config.force.point.kind, ForcePointPath::Kind::kCircle);
  EXPECT_EQ(run.config.force.point.radius, ForcePointPath{}.radius);
}

TEST(SpecOverrides, RunsByIndexAndByNameChangeOnlyThatRun) {
  const ExperimentSpec base = Parse(kRunsSpec);
  const ExperimentSpec by_index = Parse(kRunsSpec, {"runs.0.force.on=1.5"});
  const ExperimentSpec by_name = Parse(kRunsSpec, {"runs.with-feedforward.sensors.point_std=0.01"});
  ASSERT_EQ(by_index.runs.size(), 3u);
  ASSERT_EQ(by_name.runs.size(), 3u);
  EXPECT_EQ(ChangedLines(base.runs[0].resolved_yaml, by_index.runs[0].resolved_yaml),
            std::vector<std::string>{"  on: 2.0 →   on: 1.5"});
  EXPECT_EQ(base.runs[1].resolved_yaml, by_index.runs[1].resolved_yaml);
  EXPECT_EQ(base.runs[2].resolved_yaml, by_index.runs[2].resolved_yaml);
  EXPECT_EQ(base.runs[0].resolved_yaml, by_name.runs[0].resolved_yaml);
  EXPECT_EQ(ChangedLines(base.runs[1].resolved_yaml, by_name.runs[1].resolved_yaml),
            std::vector<std::string>{"  point_std: 0.002 →   point_std: 0.01"});
  EXPECT_EQ(base.runs[2].resolved_yaml, by_name.runs[2].resolved_yaml);

  // A top-level override edits the document's top level: every run sees it
  // unless the run overrides the key itself.
  const ExperimentSpec top =
      Parse(kRunsSpec, {"controller.feedforward=false", "runs.2.name=moved"});
  EXPECT_FALSE(top.runs[0].config.controller.feedforward);
  EXPECT_FALSE(top.runs[1].config.controller.feedforward);
  EXPECT_EQ(top.runs[2].name, "moved");
}

// ---------------------------------------------------------------------------

TEST(SpecSweep, GridIsTheCartesianProductInKeyOrderLastKeyFastest) {
  const ExperimentSpec spec = Parse(R"(name: noise
sweep:
  sensors.point_std: [0.0, 0.001, 0.01, 0.05]
  seed: [1, 2, 3]
)");
  EXPECT_TRUE(spec.is_sweep);
  EXPECT_EQ(spec.sweep_keys, (std::vector<std::string>{"sensors.point_std", "seed"}));
  ASSERT_EQ(spec.runs.size(), 12u);
  const double stds[] = {0.0, 0.001, 0.01, 0.05};
  const char* std_texts[] = {"0.0", "0.001", "0.01", "0.05"};
  for (int i = 0; i < 12; ++i) {
    const RunSpec& run = spec.runs[i];
    SCOPED_TRACE(run.name);
    EXPECT_EQ(run.name, "noise/" + std::to_string(i));
    EXPECT_EQ(run.base_run, "noise");
    EXPECT_EQ(run.sweep_index, i);
    EXPECT_EQ(run.config.sensors.point_std, stds[i / 3]);
    EXPECT_EQ(run.config.seed, static_cast<std::uint64_t>(i % 3 + 1));
    const std::vector<std::pair<std::string, std::string>> swept = {
        {"sensors.point_std", std_texts[i / 3]}, {"seed", std::to_string(i % 3 + 1)}};
    EXPECT_EQ(run.swept_values, swept);
  }
}

TEST(SpecSweep, EveryRunIsExpandedAndSeedCountStartsAtTheRunsSeed) {
  const ExperimentSpec spec = Parse(R"(seed: 5
runs:
  - {name: a}
  - {name: b, seed: 10}
sweep:
  seed: {count: 3}
)");
  ASSERT_EQ(spec.runs.size(), 6u);
  const std::vector<std::string> names = {"a/0", "a/1", "a/2", "b/0", "b/1", "b/2"};
  const std::vector<std::uint64_t> seeds = {5, 6, 7, 10, 11, 12};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(spec.runs[i].name, names[i]);
    EXPECT_EQ(spec.runs[i].base_run, i < 3 ? "a" : "b");
    EXPECT_EQ(spec.runs[i].sweep_index, i % 3);
    EXPECT_EQ(spec.runs[i].config.seed, seeds[i]);
    EXPECT_EQ(spec.runs[i].swept_values.at(0).second, std::to_string(seeds[i]));
  }
}

TEST(SpecSweep, SequenceValuedKeysMapsAndOverriddenAxes) {
  const ExperimentSpec spec = Parse(R"(force: {point: {path: circle}}
sweep:
  controller.poles: [[-1, -2], [-3, -4]]
  force.point.period: [1.0, 4.0]
)",
                                    {"sweep.force.point.period=[0.5, 1, 2]"});
  ASSERT_EQ(spec.runs.size(), 6u);
  EXPECT_EQ(spec.runs[4].config.controller.poles, (std::array<double, 2>{-3, -4}));
  EXPECT_EQ(spec.runs[4].config.force.point.period, 1.0);
  EXPECT_EQ(spec.runs[4].swept_values.at(0).second, "[-3, -4]");

  const ExperimentSpec maps =
      Parse("sweep:\n  controller: [{feedforward: false}, {poles: [-1, -2]}]\n");
  ASSERT_EQ(maps.runs.size(), 2u);
  EXPECT_FALSE(maps.runs[0].config.controller.feedforward);
  EXPECT_EQ(maps.runs[1].config.controller.poles, (std::array<double, 2>{-1, -2}));
  EXPECT_TRUE(maps.runs[1].config.controller.feedforward);
}

// ---------------------------------------------------------------------------

TEST(SpecRoundTrip, ResolvedYamlReadsBackToTheSameConfig) {
  const ExperimentSpec spec =
      Parse(std::string(kRunsSpec) + R"(sweep:
  sensors.point_std: [0.0, 0.0123456789]
  platform.mass: [1.1, 2.0]
)",
            {"force.off=.inf", "output.every=3", "seed=99", "estimator.initial_std.point=0.0031"});
  ASSERT_EQ(spec.runs.size(), 12u);
  for (const RunSpec& run : spec.runs) {
    SCOPED_TRACE(run.name + "\n" + run.resolved_yaml);
    EXPECT_EQ(run.resolved_yaml.find("runs:"), std::string::npos);
    EXPECT_EQ(run.resolved_yaml.find("sweep:"), std::string::npos);
    const ExperimentSpec back = ParseExperimentSpec(run.resolved_yaml, run.name);
    ASSERT_EQ(back.runs.size(), 1u);
    EXPECT_EQ(ConfigFields(back.runs[0].config), ConfigFields(run.config));
    EXPECT_EQ(back.runs[0].output_every, 3);
    EXPECT_EQ(back.runs[0].resolved_yaml, run.resolved_yaml);  // a fixed point
  }
}

TEST(SpecRoundTrip, NamesThatLookLikeOtherTypesSurvive) {
  for (const std::string name : {"'null'", "'~'", "'123'", "'a: b'", "'true'", "\"x #y\""}) {
    SCOPED_TRACE(name);
    const ExperimentSpec spec = Parse("name: " + name + "\n");
    const ExperimentSpec back = ParseExperimentSpec(spec.runs.at(0).resolved_yaml, "resolved");
    EXPECT_EQ(back.name, spec.name);
  }
}

// ---------------------------------------------------------------------------

struct BadInput {
  std::string what;  // the mistake
  std::string yaml;
  std::vector<std::string> overrides;
  std::string file;     // expected file ("spec.yaml" or "--set")
  int line;             // expected 1-based line (0: none)
  std::string key;      // expected key ("" when none applies)
  std::string message;  // expected part of the message
};

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.what; }

/// A case's name in the test output: its `what` in letters, digits and '_'.
std::string CaseName(const testing::TestParamInfo<BadInput>& info) {
  std::string name;
  for (const char c : info.param.what) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      name += c;
    } else if (!name.empty() && name.back() != '_') {
      name += '_';
    }
  }
  while (!name.empty() && name.back() == '_') name.pop_back();
  return name;
}

// Mistakes in the YAML itself and in the shape of the document.
const std::vector<BadInput> kSyntaxErrors = {
    {"malformed YAML",
     "platform:\n  mass: 1\n   inertia: [1, 2\n",
     {},
     "spec.yaml",
     3,
     "",
     "malformed YAML"},
    {"tab in indentation",  // yaml-cpp alone: "3:6: illegal map value"
     "name: x\nplatform:\n\tmass: 2\n",
     {},
     "spec.yaml",
     3,
     "",
     "spec.yaml:3:1: tab character in indentation; YAML indents with spaces"},
    {"unclosed flow",  // yaml-cpp alone: "2:25: illegal flow end"
     "name: x\nforce: {vector: [1, 2, 3}\n",
     {},
     "spec.yaml",
     2,
     "force",
     "spec.yaml:2:8: force: the '{' opened at line 2 is never closed: the '[' at 2:17 has no "
     "matching ']'"},
    {"unclosed flow in a nested block map",
     "name: x\nplatform:\n  mass: 2\n  home: [0, 0, 1,\n    0, 0, 0\nseed: 3\n",
     {},
     "spec.yaml",
     4,
     "platform.home",
     "the '[' opened at line 4 is never closed: no matching ']'"},
    {"unclosed flow in a run",
     "name: x\nruns:\n  - name: a\n    force: {vector: [1, 2}\n",
     {},
     "spec.yaml",
     4,
     "runs[0].force",
     "the '{' opened at line 4 is never closed"},
    {"unclosed flow that is a run's whole entry",  // yaml-cpp reads it as a block map's key
     "name: x\nruns:\n  - {name: a, controller: {poles: [-2, -3]}\n",
     {},
     "spec.yaml",
     3,
     "runs[0]",
     "spec.yaml:3:5: runs[0]: the '{' opened at line 3 is never closed: no matching '}'"},
    {"unclosed flow in a run, another run after it",  // yaml-cpp alone: "4:3: illegal block entry"
     "name: x\nruns:\n  - {name: a, controller: {poles: [-2, -3]}\n  - {name: b}\n",
     {},
     "spec.yaml",
     3,
     "runs[0]",
     "spec.yaml:3:5: runs[0]: the '{' opened at line 3 is never closed: no matching '}' "
     "(malformed YAML at 4:3: illegal block entry)"},
    {"unclosed flow that is an event's whole entry",
     "name: x\nforce:\n  events:\n    - {vector: [1, 0, 0], on: 1, off: 2\n"
     "    - {vector: [1, 0, 0], on: 3, off: 4}\n",
     {},
     "spec.yaml",
     4,
     "force.events[0]",
     "the '{' opened at line 4 is never closed"},
    {"tab inside a flow is no indentation: the open flow is the mistake",
     "name: x\nplatform:\n  home: [0, 0, 1,\n\t0, 0, 0\n",
     {},
     "spec.yaml",
     3,
     "platform.home",
     "the '[' opened at line 3 is never closed"},
    {"two documents", "seed: 1\n---\nseed: 2\n", {}, "spec.yaml", 3, "", "one YAML document"},
    {"a list as the document", "- 1\n- 2\n", {}, "spec.yaml", 1, "", "expected a map"},
};

// Unknown and repeated keys, and keys that do not apply.
const std::vector<BadInput> kKeyErrors = {
    {"unknown top-level key",
     "name: x\nduraton: 3\n",
     {},
     "spec.yaml",
     2,
     "duraton",
     "did you mean 'duration'?"},
    {"unknown nested key",
     "platform:\n  mas: 2\n",
     {},
     "spec.yaml",
     2,
     "platform.mas",
     "did you mean 'platform.mass'?"},
    {"duplicate key",
     "seed: 1\nduration: 2\nseed: 2\n",
     {},
     "spec.yaml",
     3,
     "seed",
     "duplicate key (first given at line 1)"},
    {"duplicate nested key",
     "controller:\n  poles: [-1, -2]\n  poles: [-3, -4]\n",
     {},
     "spec.yaml",
     3,
     "controller.poles",
     "duplicate key"},
    {"unknown design key",
     "design:\n  mas: 1.6\n",
     {},
     "spec.yaml",
     2,
     "design.mas",
     "did you mean 'design.mass'?"},
    {"position with circle",
     "force:\n  point:\n    path: circle\n    position: [0, 0, 0]\n",
     {},
     "spec.yaml",
     4,
     "force.point.position",
     "applies only to force.point.path: fixed"},
    {"radius with fixed",
     "force:\n  point: {radius: 0.3}\n",
     {},
     "spec.yaml",
     2,
     "force.point.radius",
     "applies only to force.point.path: circle"},
};

// A value of the wrong type or size for its key.
const std::vector<BadInput> kTypeErrors = {
    {"string for a number",
     "platform:\n  mass: heavy\n",
     {},
     "spec.yaml",
     2,
     "platform.mass",
     "expected a number, got 'heavy'"},
    {"quoted number",
     "duration: \"8\"\n",
     {},
     "spec.yaml",
     1,
     "duration",
     "expected a number, got the string \"8\""},
    {"map for a sequence",
     "platform:\n  inertia: {x: 1}\n",
     {},
     "spec.yaml",
     2,
     "platform.inertia",
     "expected a sequence of 3 numbers, got a map"},
    {"scalar for a map", "plant: bdf\n", {}, "spec.yaml", 1, "plant", "expected a map"},
    {"home of 3",
     "platform:\n  home: [0, 0, 1]\n",
     {},
     "spec.yaml",
     2,
     "platform.home",
     "expected a sequence of 6 numbers, got 3 elements"},
    {"one pole",
     "controller: {poles: [-1]}\n",
     {},
     "spec.yaml",
     1,
     "controller.poles",
     "got 1 element"},
    {"angles of 5",
     "platform:\n  base_angles_deg: [0, 60, 120, 180, 240]\n",
     {},
     "spec.yaml",
     2,
     "platform.base_angles_deg",
     "6 numbers"},
    {"bad vector element",
     "force:\n  vector: [1, x, 7]\n",
     {},
     "spec.yaml",
     2,
     "force.vector[1]",
     "expected a number"},
    {"non-integer seed",
     "seed: 1.5\n",
     {},
     "spec.yaml",
     1,
     "seed",
     "expected a non-negative integer"},
    {"negative seed", "seed: -1\n", {}, "spec.yaml", 1, "seed", "non-negative"},
    {"non-integer every",
     "output:\n  every: 2.5\n",
     {},
     "spec.yaml",
     2,
     "output.every",
     "expected an integer"},
    {"not a bool",
     "controller: {feedforward: maybe}\n",
     {},
     "spec.yaml",
     1,
     "controller.feedforward",
     "expected true or false"},
    {"unknown method",
     "plant:\n  method: rk4\n",
     {},
     "spec.yaml",
     2,
     "plant.method",
     "expected one of: bdf, adams"},
    {"unknown path",
     "force:\n  point:\n    path: square\n",
     {},
     "spec.yaml",
     3,
     "force.point.path",
     "expected one of: fixed, circle"},
    {"design inertia of 2",
     "design:\n  inertia: [1, 2]\n",
     {},
     "spec.yaml",
     2,
     "design.inertia",
     "expected a sequence of 3 numbers, got 2 elements"},
    {"non-integer delay",
     "sensors:\n  delay: 1.5\n",
     {},
     "spec.yaml",
     2,
     "sensors.delay",
     "expected an integer"},
    {"unknown controller kind",
     "controller:\n  kind: pid\n",
     {},
     "spec.yaml",
     2,
     "controller.kind",
     "expected one of: pole-placement, lqr"},
    {"state weights of 6",
     "controller:\n  lqr:\n    state_weights: [1, 1, 1, 1, 1, 1]\n",
     {},
     "spec.yaml",
     3,
     "controller.lqr.state_weights",
     "expected a sequence of 12 numbers, got 6 elements"},
    {"input weights of 7",
     "controller:\n  lqr:\n    input_weights: [1, 1, 1, 1, 1, 1, 1]\n",
     {},
     "spec.yaml",
     3,
     "controller.lqr.input_weights",
     "expected a sequence of 6 numbers, got 7 elements"},
    {"unknown estimator kind",
     "estimator:\n  kind: ukf\n",
     {},
     "spec.yaml",
     2,
     "estimator.kind",
     "expected one of: ekf, mh-ekf"},
    {"unknown point axis",
     "sensors:\n  point_axes: [x, w]\n",
     {},
     "spec.yaml",
     2,
     "sensors.point_axes[1]",
     "unknown axis 'w'; expected x, y or z"},
    {"repeated point axis",
     "sensors:\n  point_axes:\n    - z\n    - z\n",
     {},
     "spec.yaml",
     4,
     "sensors.point_axes[1]",
     "axis z given twice"},
    {"point axes not a sequence",
     "sensors:\n  point_axes: x\n",
     {},
     "spec.yaml",
     2,
     "sensors.point_axes",
     "expected a sequence of axes"},
    {"delay in seconds",
     "",
     {"sensors.delay=0.005"},
     "--set",
     0,
     "sensors.delay",
     "expected an integer, got '0.005' (unit: samples)"},
    {"duration as a word, with its unit",
     "duration: long\n",
     {},
     "spec.yaml",
     1,
     "duration",
     "expected a number, got 'long' (unit: s)"},
};

// Well-typed values that the config rejects (Validate(), the platform at home,
// the LQR design), at the line that set them.
const std::vector<BadInput> kValueErrors = {
    {"zero mass",
     "platform:\n  mass: 0\n",
     {},
     "spec.yaml",
     2,
     "platform.mass",
     "must be a positive finite number"},
    {"negative inertia",
     "platform:\n  inertia: [0.28,\n    -1, 0.56]\n",
     {},
     "spec.yaml",
     3,
     "platform.inertia[1]",
     "positive"},
    {"inertia violates the triangle inequality",
     "platform:\n  inertia: [0.1, 0.1, 0.5]\n",
     {},
     "spec.yaml",
     2,
     "platform.inertia",
     "triangle inequality"},
    {"negative sensor noise",
     "sensors:\n  point_std: -0.1\n",
     {},
     "spec.yaml",
     2,
     "sensors.point_std",
     ">= 0"},
    {"negative process noise",
     "estimator:\n  process_std:\n    force: -1\n",
     {},
     "spec.yaml",
     3,
     "estimator.process_std.force",
     ">= 0"},
    {"negative initial point std",
     "estimator:\n  initial_std: {point: -1}\n",
     {},
     "spec.yaml",
     2,
     "estimator.initial_std.point",
     "must be > 0"},
    {"on after off",
     "force:\n  on: 5\n  off: 3\n",
     {},
     "spec.yaml",
     3,
     "force.off",
     "later than force.on"},
    {"on after the default off",
     "duration: 9\nforce:\n  on: 5\n",
     {},
     "spec.yaml",
     3,
     "force.off",
     "later than force.on"},
    {"unstable pole",
     "controller:\n  poles: [-2, 1]\n",
     {},
     "spec.yaml",
     2,
     "controller.poles",
     "strictly negative"},
    {"degenerate home pose",
     "platform:\n  home: [0, 0, 0, 0, 0, 0]\n",
     {},
     "spec.yaml",
     2,
     "platform.home",
     "degenerate"},
    {"legs degenerate from the joint angles",
     "seed: 2\nplatform:\n  platform_angles_deg: [-10, 10, 110, 130, 230, 250]\n"
     "  platform_radius: 0.6\n",  // vertical legs: no lateral force at the default home
     {},
     "spec.yaml",
     3,
     "platform.platform_angles_deg",
     "degenerate"},
    {"sample period longer than the duration",
     "duration: 0.0005\n",
     {},
     "spec.yaml",
     1,
     "sample_period",
     "must not exceed the duration"},
    {"non-positive sample period",
     "sample_period: 0\n",
     {},
     "spec.yaml",
     1,
     "sample_period",
     "positive"},
    {"negative duration", "seed: 3\nduration: -1\n", {}, "spec.yaml", 2, "duration", "positive"},
    {"zero every", "output: {every: 0}\n", {}, "spec.yaml", 1, "output.every", "positive"},
    {"zero circle period",
     "force:\n  point: {path: circle, period: 0}\n",
     {},
     "spec.yaml",
     2,
     "force.point.period",
     "positive"},
    {"negative design mass",
     "design:\n  mass: -1\n",
     {},
     "spec.yaml",
     2,
     "design.mass",
     "positive"},
    {"design inertia against the triangle inequality",
     "design:\n  inertia: [0.1, 0.1, 0.5]\n",
     {},
     "spec.yaml",
     2,
     "design.inertia",
     "triangle inequality"},
    {"negative resolution",
     "sensors:\n  leg_length_resolution: -1e-6\n",
     {},
     "spec.yaml",
     2,
     "sensors.leg_length_resolution",
     ">= 0"},
    {"negative delay",
     "sensors:\n  delay: -2\n",
     {},
     "spec.yaml",
     2,
     "sensors.delay",
     "whole number of samples >= 0"},
    {"negative time constant",
     "actuator:\n  time_constant: -0.01\n",
     {},
     "spec.yaml",
     2,
     "actuator.time_constant",
     ">= 0"},
    {"negative state weight",
     "controller:\n  kind: lqr\n  lqr:\n    state_weights: [1, 1, 1, 1, 1, 1, -1, 1, 1, 1, 1, 1]\n",
     {},
     "spec.yaml",
     4,
     "controller.lqr.state_weights[6]",
     "finite and >= 0"},
    {"zero pose weight",
     "controller:\n  kind: lqr\n  lqr:\n    state_weights: [1, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n",
     {},
     "spec.yaml",
     4,
     "controller.lqr.state_weights[1]",
     "finite and > 0"},
    {"zero input weight",
     "controller:\n  kind: lqr\n  lqr:\n    input_weights: [1, 1, 1, 0, 1, 1]\n",
     {},
     "spec.yaml",
     4,
     "controller.lqr.input_weights[3]",
     "finite and > 0"},
    {"negative switching rate",
     "estimator:\n  kind: mh-ekf\n  mh: {onset_rate: -0.1}\n",
     {},
     "spec.yaml",
     3,
     "estimator.mh.onset_rate",
     "must be finite and >= 0"},
    {"switching probability above one",
     "estimator:\n  kind: mh-ekf\n  mh:\n    release_rate: 2000\n",
     {},
     "spec.yaml",
     4,
     "estimator.mh.release_rate",
     "times sample_period must be <= 1"},
    {"non-positive onset force std",
     "estimator: {mh: {onset_force_std: 0}}\n",
     {},
     "spec.yaml",
     1,
     "estimator.mh.onset_force_std",
     "must be finite and > 0"},
};

// The runs: list.
const std::vector<BadInput> kRunErrors = {
    {"runs not a list", "runs: {a: 1}\n", {}, "spec.yaml", 1, "runs", "expected a sequence"},
    {"run without a name",
     "runs:\n  - controller: {feedforward: false}\n",
     {},
     "spec.yaml",
     2,
     "runs[0].name",
     "needs a name"},
    {"duplicate run names",
     "runs:\n  - name: a\n  - name: a\n",
     {},
     "spec.yaml",
     3,
     "runs[1].name",
     "duplicate run name 'a'"},
    {"run name with a slash",
     "runs:\n  - name: a/b\n",
     {},
     "spec.yaml",
     2,
     "runs[0].name",
     "must not contain '/'"},
    {"empty run name",
     "runs:\n  - name: ''\n",
     {},
     "spec.yaml",
     2,
     "runs[0].name",
     "must not be empty"},
    {"bad value in a run",
     "runs:\n  - name: a\n  - name: b\n    platform: {mass: -1}\n",
     {},
     "spec.yaml",
     4,
     "platform.mass",
     "(run 'b')"},
    {"unknown key in a run",
     "runs:\n  - name: a\n    controler: {}\n",
     {},
     "spec.yaml",
     3,
     "controler",
     "did you mean 'controller'?"},
};

// The sweep: grid.
const std::vector<BadInput> kSweepErrors = {
    {"unknown sweep key",
     "sweep:\n  sensors.point_sd: [0.1]\n",
     {},
     "spec.yaml",
     2,
     "sweep.sensors.point_sd",
     "did you mean 'sensors.point_std'?"},
    {"empty sweep list",
     "sweep:\n  seed: []\n",
     {},
     "spec.yaml",
     2,
     "sweep.seed",
     "non-empty sequence"},
    {"scalar sweep value",
     "sweep:\n  duration: 3\n",
     {},
     "spec.yaml",
     2,
     "sweep.duration",
     "non-empty sequence"},
    {"bad seed count",
     "sweep:\n  seed: {count: 0}\n",
     {},
     "spec.yaml",
     2,
     "sweep.seed.count",
     "positive"},
    {"invalid sweep point",
     "sweep:\n  platform.mass:\n    - 1.0\n    - -2.0\n",
     {},
     "spec.yaml",
     4,
     "platform.mass",
     "(run 'experiment/1')"},
    {"wrongly typed sweep value",
     "sweep:\n  controller.feedforward: [true, 3]\n",
     {},
     "spec.yaml",
     2,
     "controller.feedforward",
     "expected true or false"},
};

// --set KEY=VALUE.
const std::vector<BadInput> kOverrideErrors = {
    {"override without '='", "", {"sensors.point_std"}, "--set", 0, "", "expected KEY=VALUE"},
    {"unknown override key",
     "",
     {"sensors.pointstd=1"},
     "--set",
     0,
     "sensors.pointstd",
     "did you mean 'sensors.point_std'?"},
    {"override of an unknown run",
     "runs:\n  - {name: a}\n",
     {"runs.b.seed=3"},
     "--set",
     0,
     "runs.b.seed",
     "no run named 'b'"},
    {"override of a run index out of range",
     "runs:\n  - {name: a}\n",
     {"runs.1.seed=3"},
     "--set",
     0,
     "runs.1.seed",
     "out of range"},
    {"override of a run without runs:",
     "",
     {"runs.0.seed=3"},
     "--set",
     0,
     "runs.0.seed",
     "out of range"},
    {"unknown key in a run override",
     "runs:\n  - {name: a}\n",
     {"runs.a.controler.poles=1"},
     "--set",
     0,
     "runs.a.controler.poles",
     "did you mean 'runs.a.controller.poles'?"},
    {"invalid override value",
     "",
     {"platform.mass=-1"},
     "--set",
     0,
     "platform.mass",
     "(in --set 'platform.mass=-1')"},
    {"malformed override value",
     "",
     {"controller.poles=[1,"},
     "--set",
     0,
     "controller.poles",
     "malformed YAML value"},
    {"wrongly typed override value",
     "",
     {"seed=abc"},
     "--set",
     0,
     "seed",
     "expected a non-negative integer"},
    {"design override", "", {"design.gravity=-1"}, "--set", 0, "design.gravity", ">= 0"},
};

// `show --diff`: the keys that differ from the defaults, a design key
// against the run's own platform value.
TEST(KeysDifferingFromDefaults, PlatformAgainstDefaultsDesignAgainstPlatform) {
  const RunSpec run = ParseOne(
      "seed: 3\nplatform: {mass: 2.0}\ndesign: {mass: 1.5, inertia: [0.28, 0.28, 0.56], "
      "gravity: 9.0}\ncontroller: {feedforward: false}\n");
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"seed", "3"},
      {"platform.mass", "2.0"},
      {"design.mass", "1.5"},  // the default, but not the run's platform.mass
      {"design.gravity", "9.0"},
      {"controller.feedforward", "false"},
  };  // design.inertia equals the platform's: not listed
  EXPECT_EQ(KeysDifferingFromDefaults(run), expected);
  EXPECT_TRUE(KeysDifferingFromDefaults(ParseOne("name: x\n")).empty());
}

// Poses the run would stop at its first sample (or later, for a reference),
// named by the key that is wrong, with a unit hint where the value looks like
// another unit.
const std::vector<BadInput> kPoseErrors = {
    {"platform radius too small for the conditioning monitor",
     "platform: {platform_radius: 0.01}\n",
     {},
     "spec.yaml",
     1,
     "platform.platform_radius",
     "would stop the run at t = 0 s (singular): B(q) has σ_min/σ_max = 0.00386"},
    {"initial pose in degrees",
     "initial: {pose: [0, 0, 1, 0, 90, 0]}\n",
     {},
     "spec.yaml",
     1,
     "initial.pose",
     "θy = 90 rad looks like degrees (90° = 1.571 rad?)"},
    {"design home in millimetres",
     "design: {home: [0, 0, 1000, 0, 0, 0]}\n",
     {},
     "spec.yaml",
     1,
     "design.home",
     "z = 1000 m looks like millimetres (1 m?)"},
    {"platform radii in millimetres",
     "seed: 1\nplatform: {base_radius: 600, platform_radius: 400}\n",
     {},
     "spec.yaml",
     2,
     "platform.base_radius",
     "platform.base_radius = 600 m looks like millimetres (0.6 m?)"},
    {"reference past the angle chart",
     "reference:\n  path: sinusoid\n  frequency: 0.25\n  amplitude: [0, 0, 0, 0, 1.5, 0]\n",
     {},
     "spec.yaml",
     4,
     "reference.amplitude",
     "at t = 0.734 s (angle-chart)"},
    {"reference amplitude in millimetres",
     "reference:\n  path: sinusoid\n  amplitude: [0, 0, 900, 0, 0, 0]\n",
     {},
     "spec.yaml",
     3,
     "reference.amplitude",
     "z = 900 m looks like millimetres (0.9 m?)"},
    {"stroke range shorter than the legs at home",
     "actuator:\n  stroke_max: 0.5\n",
     {},
     "spec.yaml",
     2,
     "actuator.stroke_max",
     "(stroke): leg 1 length 1.07345 m above the stroke range (0.5 m)"},
    {"conditioning limit above the platform's",
     "monitor:\n  min_conditioning: 0.5\n",
     {},
     "spec.yaml",
     2,
     "monitor.min_conditioning",
     "σ_min/σ_max = 0.154, below monitor.min_conditioning = 0.5"},
    {"initial pose below the base",
     "initial:\n  pose: [0, 0, 0.1, 0.5, 0, 0]\n",
     {},
     "spec.yaml",
     2,
     "initial.pose",
     "(below-base)"},
    {"design radius in millimetres",
     "design: {base_radius: 600}\n",
     {},
     "spec.yaml",
     1,
     "design.base_radius",
     "design.base_radius = 600 m looks like millimetres (0.6 m?)"},
    {"design platform too small for the conditioning monitor",
     "design: {platform_radius: 0.01}\n",
     {},
     "spec.yaml",
     1,
     "design.platform_radius",
     "the design model at its home pose [0, 0, 1, 0, 0, 0] would stop the run at t = 0 s "
     "(singular)"},
    {"initial pose by --set in degrees",
     "",
     {"initial.pose=[0, 0, 1, 0, 30, 0]"},
     "--set",
     0,
     "initial.pose",
     "θy = 30 rad looks like degrees (30° = 0.5236 rad?)"},
};

class SpecErrorCatalogue : public testing::TestWithParam<BadInput> {};

TEST_P(SpecErrorCatalogue, NamesFileLineAndKey) {
  const BadInput& c = GetParam();
  SCOPED_TRACE(c.what);
  try {
    Parse(c.yaml, c.overrides);
    ADD_FAILURE() << "no SpecError for: " << c.what;
  } catch (const SpecError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), c.file) << what;
    EXPECT_EQ(e.line(), c.line) << what;
    EXPECT_EQ(e.key(), c.key) << what;
    const std::string prefix = c.file + ":" + std::to_string(c.line) + ":";
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
    if (!c.key.empty()) {
      EXPECT_NE(what.find(": " + c.key + ": "), std::string::npos) << what;
    }
    EXPECT_NE(what.find(c.message), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Syntax, SpecErrorCatalogue, testing::ValuesIn(kSyntaxErrors), CaseName);
INSTANTIATE_TEST_SUITE_P(Keys, SpecErrorCatalogue, testing::ValuesIn(kKeyErrors), CaseName);
INSTANTIATE_TEST_SUITE_P(Types, SpecErrorCatalogue, testing::ValuesIn(kTypeErrors), CaseName);
INSTANTIATE_TEST_SUITE_P(Values, SpecErrorCatalogue, testing::ValuesIn(kValueErrors), CaseName);
INSTANTIATE_TEST_SUITE_P(Runs, SpecErrorCatalogue, testing::ValuesIn(kRunErrors), CaseName);
INSTANTIATE_TEST_SUITE_P(Sweeps, SpecErrorCatalogue, testing::ValuesIn(kSweepErrors), CaseName);
INSTANTIATE_TEST_SUITE_P(Overrides, SpecErrorCatalogue, testing::ValuesIn(kOverrideErrors),
                         CaseName);
INSTANTIATE_TEST_SUITE_P(Poses, SpecErrorCatalogue, testing::ValuesIn(kPoseErrors), CaseName);

TEST(SpecErrors, ColumnsPointAtTheValue) {
  try {
    Parse("platform:\n  inertia: [0.28, -1, 0.56]\n");
    FAIL() << "no SpecError";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.column(), 19) << e.what();  // the element -1
    EXPECT_EQ(std::string(e.what()).rfind("spec.yaml:2:19: platform.inertia[1]: ", 0), 0u)
        << e.what();
  }
  try {
    Parse("", {"platform.mass=-1"});
    FAIL() << "no SpecError";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.column(), 15) << e.what();  // the value after "platform.mass="
  }
}

TEST(SpecErrors, FormatIsFileLineColumnKeyMessage) {
  const SpecError e("f.yaml", 3, 7, "platform.mass", "must be positive\nreally");
  EXPECT_STREQ(e.what(), "f.yaml:3:7: platform.mass: must be positive really");
  EXPECT_EQ(e.file(), "f.yaml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.column(), 7);
  EXPECT_EQ(e.key(), "platform.mass");
}

// ---------------------------------------------------------------------------

TEST(SpecLoad, ReadsAFileAndNamesItInErrors) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("spec_yaml_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string good = (dir / "good.yaml").string();
  const std::string bad = (dir / "bad.yaml").string();
  std::ofstream(good) << "name: from-file\nseed: 4\n";
  std::ofstream(bad) << "name: x\nplatform:\n  mass: -3\n";

  const ExperimentSpec spec = LoadExperimentSpec(good, {"seed=5"});
  EXPECT_EQ(spec.source, good);
  EXPECT_EQ(spec.name, "from-file");
  EXPECT_EQ(spec.runs.at(0).config.seed, 5u);

  try {
    LoadExperimentSpec(bad);
    ADD_FAILURE() << "no SpecError";
  } catch (const SpecError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad + ":3:9: platform.mass: ", 0), 0u) << e.what();
  }
  const std::string missing = (dir / "missing.yaml").string();
  try {
    LoadExperimentSpec(missing);
    ADD_FAILURE() << "no SpecError";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(std::string(e.what()).rfind(missing + ": cannot read", 0), 0u)
        << e.what();  // no :0:0
  }
  try {
    LoadExperimentSpec(dir.string());
    ADD_FAILURE() << "no SpecError";
  } catch (const SpecError& e) {
    EXPECT_EQ(std::string(e.what()), dir.string() + ": cannot read the spec: it is a directory");
  }
  std::filesystem::remove_all(dir);
}

// The CSV reader names the previous time as the number it read (the shortest
// text of that double, common/number_format.h), not in fixed six decimals.
TEST(SpecLoad, ProfileTimeNotIncreasingNamesThePreviousTime) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("spec_yaml_csv_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string spec = (dir / "spec.yaml").string();
  const std::string csv = (dir / "data.csv").string();
  std::ofstream(spec) << "force: {profile: data.csv}\n";
  std::ofstream(csv) << "t,fx,fy,fz,rx,ry,rz\n0,0,0,0,0,0,0\n0.25,0,0,0,0,0,0\n"
                        "0.25,0,0,0,0,0,0\n";
  try {
    LoadExperimentSpec(spec);
    ADD_FAILURE() << "no SpecError";
  } catch (const SpecError& e) {
    EXPECT_EQ(std::string(e.what()),
              csv +
                  ":4:1: force.profile: column t: must increase strictly from row to row "
                  "(previous 0.25)");  // not "0.250000"
  }
  std::filesystem::remove_all(dir);
}

// The resolved YAML of every run of `text` as yaml-cpp's emitter writes it.
void ExpectResolvedAsYamlCpp(const std::string& text) {
  SCOPED_TRACE(text);
  const ExperimentSpec spec = Parse(text);
  ASSERT_FALSE(spec.runs.empty());
  for (const RunSpec& run : spec.runs) {
    spec_detail::Resolved r;
    r.name = spec.name;
    r.config = run.config;
    r.output_every = run.output_every;
    EXPECT_EQ(run.resolved_yaml, spec_detail::EmitResolvedByYamlCpp(r)) << run.name;
  }
}

TEST(SpecResolvedYaml, IsYamlCppsTextForEveryKindOfValue) {
  ExpectResolvedAsYamlCpp("{}");
  ExpectResolvedAsYamlCpp(
      "name: pushes\nduration: 2\nforce:\n  events:\n"
      "    - {vector: [0, 0, 5], on: 0.5, off: 1, point: [0.1, 0, 0]}\n"
      "    - {vector: [2, -1, 0], on: 1.2, off: 1.5, ramp: 0.1}\n");
  ExpectResolvedAsYamlCpp(
      "name: circle\nforce: {vector: [1, 2, 3], on: 1, off: .inf,"
      " point: {path: circle, radius: 0.1, period: 2}}\n"
      "reference: {path: sinusoid, amplitude: [0, 0, 0.01, 0, 0, 0], frequency: 0.5}\n"
      "sensors: {point_axes: [x, z], delay: 2}\n"
      "estimator: {kind: mh-ekf, initial_std: {point: 0.2}}\n"
      "controller: {kind: lqr, integral: true, feedforward: false}\n"
      "initial: {pose: [0, 0, 1.01, 0, 0, 0.001]}\n"
      "plant: {method: bdf, rtol: 1.0e-7}\noutput: {every: 10}\n");
  ExpectResolvedAsYamlCpp(
      "name: sweep\nruns:\n  - {name: a}\n  - {name: b, controller: {poles: [-4, -5]}}\n"
      "sweep: {seed: {count: 3}, actuator.time_constant: [0.001, 0.1]}\n");
}

TEST(SpecKeys, SpecKeyUnitIsTheDocumentedUnit) {
  for (const SpecKeyDoc& doc : DocumentSpecKeys()) {
    const std::optional<std::string> unit = SpecKeyUnit(doc.key);
    ASSERT_TRUE(unit.has_value()) << doc.key;
    EXPECT_EQ(*unit, doc.unit) << doc.key;
  }
  EXPECT_EQ(SpecKeyUnit("controller.pole"), std::nullopt);
  EXPECT_EQ(SpecKeyUnit(""), std::nullopt);
}

TEST(SpecResolvedYaml, TextYamlCppQuotesIsWrittenByYamlCpp) {
  for (const std::string name : {"'two words'", "'a: b'", "'#hash'", "'null'", "'-'", "'x,y'",
                                 "\"quote\\\"d\"", "'ümlaut'", "'trailing '", "'[a]'"}) {
    ExpectResolvedAsYamlCpp("name: " + name + "\n");
  }
}

}  // namespace
}  // namespace stewart
