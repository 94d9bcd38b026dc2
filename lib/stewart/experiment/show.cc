#include "stewart/experiment/show.h"

#include <cstdio>
#include <set>
#include <sstream>

#include "stewart/experiment/output_size.h"
#include "stewart/sim/closed_loop.h"

namespace stewart {

std::vector<std::string> SpecWarnings(const ExperimentSpec& spec) {
  std::vector<std::string> warnings = spec.warnings;
  std::size_t late = 0;
  const RunSpec* first = nullptr;
  for (const RunSpec& run : spec.runs) {
    if (run.config.steady_from < run.config.duration) continue;
    ++late;
    if (first == nullptr) first = &run;
  }
  if (first != nullptr) {
    std::ostringstream w;
    w << "metrics.steady_from = " << first->config.steady_from
      << " s is at or past duration = " << first->config.duration << " s in " << late << " of "
      << spec.runs.size() << " runs (first: '" << first->name
      << "'): their steady_angle_error is NaN (printed n/a); lower metrics.steady_from";
    warnings.push_back(w.str());
  }
  return warnings;
}

std::string FormatShow(const ExperimentSpec& spec, const std::string& output_path, bool resolved) {
  std::ostringstream os;
  os << "spec: " << spec.source << "\n"
     << "name: " << spec.name << "\n"
     << "output: " << output_path << "\n"
     << (spec.is_sweep ? "sweep points: " : "runs: ") << spec.runs.size() << "\n";
  if (spec.is_sweep) {
    os << "swept keys:";
    for (const std::string& key : spec.sweep_keys) os << " " << key;
    os << "\n";
  }
  os << "\n| # | run | seed | samples | swept values |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    const RunSpec& run = spec.runs[i];
    std::string swept;
    for (const auto& [key, value] : run.swept_values)
      swept += (swept.empty() ? "" : " ") + key + "=" + value;
    os << "| " << i << " | " << run.name << " | " << run.config.seed << " | "
       << CountSamples(run.config) << " | " << swept << " |\n";
  }
  os << FormatTraceSizes(spec);
  if (!resolved) return os.str();
  std::set<std::string> shown;
  for (const RunSpec& run : spec.runs) {
    const std::string base = spec.is_sweep ? run.base_run : run.name;
    if (!shown.insert(base).second) continue;
    os << "\n# resolved spec of run '" << base << "'"
       << (spec.is_sweep ? " (its first point, " + run.name + ")" : "") << "\n"
       << run.resolved_yaml;
    if (!run.resolved_yaml.empty() && run.resolved_yaml.back() != '\n') os << "\n";
  }
  return os.str();
}

}  // namespace stewart
