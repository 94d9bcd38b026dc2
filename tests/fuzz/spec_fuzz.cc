// libFuzzer target for the experiment-spec loader and the --set parser:
// ParseExperimentSpec(yaml_text, source, overrides) of experiment/spec.h.
//
// Input format (also that of tests/fuzz/regressions/, replayed by
// tests/experiment/spec_fuzz_regression_test.cc): the YAML document is every
// byte before the first "\n--set "; each further "\n--set " starts one
// KEY=VALUE override, which runs up to the next marker (it may contain
// newlines). A file without the marker is a plain spec, so experiments/*.yaml
// are valid seeds as they are.
//
// The contract checked: ParseExperimentSpec returns, or throws SpecError
// (spec.h: "Throws SpecError on any bad input"). Any other exception, a
// crash, a sanitizer report, a timeout or an out-of-memory is a bug. On
// success, each run's resolved YAML must load again, without overrides, to
// the same resolved YAML (the trace's `spec` attribute is meant to reproduce
// the run; tests/experiment/spec_yaml_test.cc checks the same round trip).
//
// Work budget. Resolving a run costs a few milliseconds under ASan, and a
// spec may legitimately hold up to 100 000 runs (runs × sweep points, the
// loader's limit), so a valid 5 000-point sweep is slow, not a bug. Before
// calling the loader, the target estimates the number of runs with yaml-cpp
// (the same sweep/--set semantics) and skips inputs between kRunBudget and
// the loader's limit; inputs beyond the limit still go through, since the
// loader must reject them at once. A reference that moves is checked at
// every sample of the run (a sinusoid over one period when its periods span
// whole samples), about 10 µs a sample under ASan: inputs that may have a
// moving reference and more than kSampleBudget samples in all are valid but
// slow too.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "stewart/experiment/spec.h"

namespace {

const char kMarker[] = "\n--set ";

void Split(const std::string& input, std::string* yaml, std::vector<std::string>* overrides) {
  const std::string marker(kMarker);
  std::size_t end = input.find(marker);
  *yaml = input.substr(0, end);
  while (end != std::string::npos) {
    const std::size_t start = end + marker.size();
    end = input.find(marker, start);
    overrides->push_back(input.substr(start, end == std::string::npos ? end : end - start));
  }
}

constexpr double kRunBudget = 64;          // runs resolved per input, at most
constexpr double kSampleBudget = 2e5;      // reference samples checked per input, at most
constexpr double kLoaderMaxRuns = 100000;  // kMaxRuns of lib/stewart/experiment/spec/sweep.h

/// Points of one sweep axis (1 when the loader would reject it anyway).
double AxisSize(const YAML::Node& values) {
  if (values.IsSequence()) return std::max<double>(1, values.size());
  if (values.IsMap() && values["count"] && values["count"].IsScalar()) {
    try {
      return std::max(1.0, values["count"].as<double>());
    } catch (const YAML::Exception&) {
    }
  }
  return 1;
}

/// The number of runs the loader would resolve, approximately; 0 when the
/// YAML does not even parse.
double EstimateRuns(const std::string& yaml, const std::vector<std::string>& overrides) {
  try {
    const YAML::Node root = YAML::Load(yaml);
    double runs = 1;
    std::map<std::string, double> axes;
    if (root.IsMap()) {
      if (root["runs"] && root["runs"].IsSequence())
        runs = std::max<double>(1, root["runs"].size());
      const YAML::Node sweep = root["sweep"];
      if (sweep && sweep.IsMap()) {
        for (auto it = sweep.begin(); it != sweep.end(); ++it) {
          if (it->first.IsScalar()) axes[it->first.Scalar()] = AxisSize(it->second);
        }
      }
    }
    for (const std::string& o : overrides) {
      const std::size_t eq = o.find('=');
      if (eq == std::string::npos) continue;
      const std::string key = o.substr(0, eq);
      if (key != "sweep" && key.rfind("sweep.", 0) != 0) continue;
      const YAML::Node value = YAML::Load(o.substr(eq + 1));
      if (key == "sweep") {
        axes.clear();
        if (value.IsMap()) {
          for (auto it = value.begin(); it != value.end(); ++it) {
            if (it->first.IsScalar()) axes[it->first.Scalar()] = AxisSize(it->second);
          }
        }
      } else {
        axes[key.substr(6)] = AxisSize(value);
      }
    }
    for (const auto& axis : axes) runs *= axis.second;
    return runs;
  } catch (...) {  // yaml-cpp's exceptions: the loader reports them itself
    return 0;
  }
}

/// The most samples a run of the input may have: the largest duration over
/// the smallest sample period found anywhere in it (keys, runs, sweep
/// values, --set), with the defaults (8 s, 1 ms); 0 when it does not parse.
double EstimateSamples(const std::string& yaml, const std::vector<std::string>& overrides) {
  double duration = 8, period = 1e-3;
  auto scan = [&](const std::string& key, const YAML::Node& value) {
    std::vector<YAML::Node> values;
    if (value.IsSequence()) {
      for (const YAML::Node& v : value) values.push_back(v);
    } else {
      values.push_back(value);
    }
    for (const YAML::Node& v : values) {
      if (!v.IsScalar()) continue;
      try {
        const double x = v.as<double>();
        if (key == "duration") duration = std::max(duration, x);
        if (key == "sample_period" && x > 0) period = std::min(period, x);
      } catch (const YAML::Exception&) {
      }
    }
  };
  std::function<void(const YAML::Node&, int)> walk = [&](const YAML::Node& node, int depth) {
    if (depth > 8) return;
    if (node.IsMap()) {
      for (auto it = node.begin(); it != node.end(); ++it) {
        if (it->first.IsScalar()) scan(it->first.Scalar(), it->second);
        walk(it->second, depth + 1);
      }
    } else if (node.IsSequence()) {
      for (const YAML::Node& v : node) walk(v, depth + 1);
    }
  };
  try {
    walk(YAML::Load(yaml), 0);
    for (const std::string& o : overrides) {
      const std::size_t eq = o.find('=');
      if (eq == std::string::npos) continue;
      std::string key = o.substr(0, eq);
      key = key.substr(key.rfind('.') == std::string::npos ? 0 : key.rfind('.') + 1);
      const YAML::Node value = YAML::Load(o.substr(eq + 1));
      scan(key, value);
      walk(value, 0);
    }
  } catch (...) {  // yaml-cpp's exceptions: the loader reports them itself
    return 0;
  }
  return duration / period;
}

/// Whether the input may give a run a reference that moves.
bool MayMoveReference(const std::string& input) {
  return input.find("sinusoid") != std::string::npos || input.find("profile") != std::string::npos;
}

[[noreturn]] void Bug(const char* what, const std::string& detail) {
  std::fprintf(stderr, "spec_fuzz: BUG: %s: %s\n", what, detail.c_str());
  std::fflush(stderr);
  std::abort();  // a crash libFuzzer records, with the input that caused it
}

void CheckRoundTrip(const stewart::ExperimentSpec& spec) {
  if (spec.runs.empty()) Bug("no runs", spec.name);
  for (const stewart::RunSpec& run : spec.runs) {
    stewart::ExperimentSpec again;
    try {
      again = stewart::ParseExperimentSpec(run.resolved_yaml, "resolved.yaml");
    } catch (const stewart::SpecError& e) {
      Bug("the resolved YAML of a valid run does not load",
          std::string(e.what()) + "\n" + run.resolved_yaml);
    }
    if (again.runs.size() != 1 || again.runs[0].resolved_yaml != run.resolved_yaml) {
      Bug("the resolved YAML does not round-trip",
          run.resolved_yaml + "\n---- became ----\n" +
              (again.runs.empty() ? std::string("(no run)") : again.runs[0].resolved_yaml));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string yaml;
  std::vector<std::string> overrides;
  Split(std::string(reinterpret_cast<const char*>(data), size), &yaml, &overrides);
  const double runs = EstimateRuns(yaml, overrides);
  if (runs > kRunBudget && runs <= kLoaderMaxRuns) return -1;  // valid but slow: skip
  if (MayMoveReference(std::string(reinterpret_cast<const char*>(data), size)) &&
      std::max(1.0, runs) * EstimateSamples(yaml, overrides) > kSampleBudget) {
    return -1;  // valid but slow: skip
  }
  stewart::ExperimentSpec spec;
  try {
    spec = stewart::ParseExperimentSpec(yaml, "fuzz.yaml", overrides);
  } catch (const stewart::SpecError& e) {
    if (std::string(e.what()).empty()) Bug("SpecError without a message", "");
    return 0;  // documented: bad input
  } catch (const std::exception& e) {
    Bug("undocumented exception escaped ParseExperimentSpec", e.what());
  } catch (...) {
    Bug("undocumented exception escaped ParseExperimentSpec", "(not a std::exception)");
  }
  CheckRoundTrip(spec);
  return 0;
}
