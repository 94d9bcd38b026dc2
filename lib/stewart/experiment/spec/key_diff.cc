// KeysDifferingFromDefaults (experiment/spec.h): the resolved spec of a run
// against the defaults, key by key, as `stewart-run show --diff` prints it.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "stewart/experiment/spec.h"
#include "stewart/experiment/spec/serialise.h"

namespace stewart {

std::vector<std::pair<std::string, std::string>> KeysDifferingFromDefaults(const RunSpec& run) {
  using namespace spec_detail;
  std::map<std::string, std::string> defaults;
  for (const auto& [spec, node] : Serialize(Resolved{}, true)) defaults[spec->key] = EmitFlow(node);
  Resolved r;
  r.config = run.config;
  r.output_every = run.output_every;
  const auto values = Serialize(r, false);
  std::map<std::string, std::string> platform;  // the design keys' defaults
  for (const auto& [spec, node] : values) {
    if (spec->key.rfind("platform.", 0) == 0) platform[spec->key] = EmitFlow(node);
  }
  std::vector<std::pair<std::string, std::string>> differing;
  for (const auto& [spec, node] : values) {
    if (spec->key == "name") continue;
    const std::string value = EmitFlow(node);
    const std::string& base =
        spec->design ? platform["platform" + spec->key.substr(6)] : defaults[spec->key];
    if (value != base) differing.emplace_back(spec->key, value);
  }
  return differing;
}

}  // namespace stewart
