#include <set>
#include <sstream>
#include <string>

#include "stewart/experiment/show.h"

namespace stewart {

std::string FormatKeyDiffs(const ExperimentSpec& spec) {
  std::ostringstream os;
  std::set<std::string> shown;
  for (const RunSpec& run : spec.runs) {
    const std::string base = spec.is_sweep ? run.base_run : run.name;
    if (!shown.insert(base).second) continue;
    const auto differing = KeysDifferingFromDefaults(run);
    os << "\n# keys of run '" << base << "'"
       << (spec.is_sweep ? " (its first point, " + run.name + ")" : "")
       << " that differ from the defaults (design.*: from the run's platform.*): "
       << differing.size() << "\n";
    for (const auto& [key, value] : differing) os << key << ": " << value << "\n";
  }
  return os.str();
}

}  // namespace stewart
