// An experiment as read from a YAML spec (the experiment-file contract of
// doc/spec.md): one or more runs, each a fully resolved ScenarioConfig, optionally
// expanded over a sweep grid. Plain structs; the reader behind them and
// yaml-cpp live in experiment/spec/ (its files, one concern each, from
// load.cc, the entry points, on).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stewart/common/user_error.h"
#include "stewart/sim/scenario.h"

namespace stewart {

/// Bad input in a spec file or a --set override: one line naming the file,
/// the line and column (1-based; 0 when unknown) and the dotted key. A
/// UserError (common/user_error.h).
class SpecError : public UserError {
 public:
  SpecError(std::string file, int line, int column, std::string key, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_, column_;
  std::string key_;
};

/// One run of an experiment: a group in the trace file.
struct RunSpec {
  std::string name;           // HDF5 group name; "<run>/<index>" for a sweep point
  ScenarioConfig config;      // validated
  int output_every = 1;       // keep every Nth sample in the trace
  std::string resolved_yaml;  // the fully resolved spec of this run, as YAML text
  std::string input_digest;   // digests of the files it reads (CSV profiles); "" for none
  // Sweep bookkeeping (empty / −1 when the run is not a sweep point).
  std::string base_run;  // the run this point was expanded from
  int sweep_index = -1;  // index of the point in the grid (row of /summary)
  std::vector<std::pair<std::string, std::string>> swept_values;  // dotted key → YAML value
};

/// A whole experiment file, after `runs:` overrides, `--set` overrides and
/// sweep expansion.
struct ExperimentSpec {
  std::string name;    // `name:` of the spec (default output results/<name>.h5)
  std::string source;  // the file it came from
  std::vector<RunSpec> runs;
  bool is_sweep = false;
  std::vector<std::string> sweep_keys;  // the swept dotted keys, in grid order
  /// Lines to print on stderr before running: a `--set` that every run or
  /// sweep point overrides (so it changes nothing).
  std::vector<std::string> warnings;
};

/// Reads, overrides (`KEY=VALUE`, value parsed as YAML, key a dotted path:
/// `sensors.point_std=0.05`, `runs.0.controller.feedforward=false`,
/// `runs.with-feedforward.force.on=1`), expands and validates a spec file.
/// Throws SpecError on any bad input.
ExperimentSpec LoadExperimentSpec(const std::string& path,
                                  const std::vector<std::string>& overrides = {});

/// The same from YAML text; `source` names it in error messages.
ExperimentSpec ParseExperimentSpec(const std::string& yaml_text, const std::string& source,
                                   const std::vector<std::string>& overrides = {});

/// Levenshtein distance of `a` and `b` (for "did you mean" suggestions).
std::size_t EditDistance(const std::string& a, const std::string& b);

/// One documented key of the spec: for doc/spec.md's table and `--help`.
struct SpecKeyDoc {
  std::string key;            // dotted path
  std::string default_value;  // as YAML
  std::string unit;
  std::string meaning;
};

/// Every key of the spec with its default, unit and meaning, in file order.
std::vector<SpecKeyDoc> DocumentSpecKeys();

/// The unit of the documented key `key` (DocumentSpecKeys()' unit, without
/// writing every key's default): empty when the key has none, nullopt when
/// there is no such key.
std::optional<std::string> SpecKeyUnit(const std::string& key);

/// The keys of `run`'s resolved spec whose value differs from its default,
/// as (dotted key, value as one-line YAML), in file order: a design.* key
/// against the run's own platform.* value (its default), `name` left out.
std::vector<std::pair<std::string, std::string>> KeysDifferingFromDefaults(const RunSpec& run);

}  // namespace stewart
