// The document of a spec file as layers: the top-level keys, the runs and the
// sweep axes, before `--set` overrides (overrides.h) edit it and Resolve
// (resolve.h) turns it into runs. Internal to experiment/spec/.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "stewart/experiment/spec/error_location.h"
#include "stewart/experiment/spec/layers.h"

namespace stewart::spec_detail {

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

/// Throws unless `name` is a usable run name (non-empty, no '/', no control
/// characters).
void CheckRunName(const std::string& name, const Location& loc, const std::string& key);

/// The axes of a `sweep:` map (replacing any earlier ones).
std::vector<SweepAxis> ReadSweep(const YAML::Node& node, const Location& where,
                                 const SourcePtr& source);

/// Parses the YAML `text` of `file` into its document; throws SpecError on
/// malformed YAML, more than one YAML document and any unknown, repeated or
/// wrongly typed key.
Document ReadDocument(const std::string& text, const std::string& file);

}  // namespace stewart::spec_detail
