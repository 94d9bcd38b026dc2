#include "stewart/experiment/spec/resolve.h"

#include <utility>
#include <vector>

#include "stewart/experiment/spec/decode.h"
#include "stewart/experiment/spec/profiles.h"
#include "stewart/experiment/spec/serialise.h"
#include "stewart/experiment/spec/sweep.h"
#include "stewart/experiment/spec/validate.h"

namespace stewart::spec_detail {
namespace {

/// A run before sweep expansion: the top level merged with its overrides.
struct BaseRun {
  std::string name;
  Layer leaves;
  Location location;
};

/// The experiment's name, unique run names (checked after --set renames),
/// and at least one run where `runs:` is given.
void CheckNames(const Document& doc, const std::string& name) {
  if (const auto it = doc.top.find("name"); it != doc.top.end()) {
    CheckRunName(name, LocationOf(it->second), "name");
  }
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
}

std::vector<BaseRun> BaseRuns(const Document& doc, const std::string& name) {
  std::vector<BaseRun> bases;
  if (doc.runs.empty()) {
    bases.push_back({name, doc.top, doc.location});
    return bases;
  }
  for (const RunLayer& run : doc.runs) {
    BaseRun b{run.name, doc.top, run.location};
    Merge(b.leaves, run.layer);
    bases.push_back(std::move(b));
  }
  return bases;
}

/// Reads the profiles of, validates and serialises the decoded run `r` into
/// `run`.
void Complete(Resolved& r, const Layer& leaves, const Location& location,
              const std::string& context, const std::string& spec_file, ProfileCache& profiles,
              RunSpec& run) {
  run.input_digest = LoadProfiles(r, leaves, spec_file, profiles);
  ValidateRun(r, leaves, location, context);
  run.config = r.config;
  run.output_every = r.output_every;
  run.resolved_yaml = EmitResolved(r);
}

/// Every point of the sweep grid over `base`, as runs <base>/<index>.
void ExpandSweep(const Document& doc, const BaseRun& base, std::size_t base_runs,
                 ProfileCache& profiles, ExperimentSpec& spec) {
  const std::vector<Axis> axes = ExpandAxes(doc.sweep, Decode(base.leaves));
  const std::size_t total = GridSize(axes, doc.sweep, base_runs);
  for (std::size_t index = 0; index < total; ++index) {
    const std::vector<std::size_t> digit = GridPoint(axes, index);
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
    Complete(resolved, leaves, base.location, " (run '" + run.name + "')", spec.source, profiles,
             run);
    spec.runs.push_back(std::move(run));
  }
}

}  // namespace

ExperimentSpec Resolve(const Document& doc) {
  ExperimentSpec spec;
  spec.source = doc.source->file;
  spec.name = Decode(doc.top).name;
  CheckNames(doc, spec.name);
  const std::vector<BaseRun> bases = BaseRuns(doc, spec.name);
  const bool named_runs = doc.has_runs || !doc.sweep.empty();
  spec.is_sweep = !doc.sweep.empty();
  for (const SweepAxis& s : doc.sweep) spec.sweep_keys.push_back(s.key);

  ProfileCache profiles;
  for (const BaseRun& base : bases) {
    if (spec.is_sweep) {
      ExpandSweep(doc, base, bases.size(), profiles, spec);
      continue;
    }
    Resolved resolved = Decode(base.leaves);
    RunSpec run;
    run.name = base.name;
    Complete(resolved, base.leaves, base.location, named_runs ? " (run '" + base.name + "')" : "",
             spec.source, profiles, run);
    spec.runs.push_back(std::move(run));
  }
  return spec;
}

}  // namespace stewart::spec_detail
