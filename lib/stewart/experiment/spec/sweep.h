// The sweep grid: each `sweep:` axis as one layer per value, and the grid's
// points in mixed radix (last key fastest). Internal to experiment/spec/.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "stewart/experiment/spec/document.h"
#include "stewart/experiment/spec/key_table.h"
#include "stewart/experiment/spec/layers.h"

namespace stewart::spec_detail {

// Fuzz fix: every run of a spec is resolved (and kept in memory) up front,
// so `seed: {count: 1000000000}` or a few long axes hung the loader and
// exhausted memory. A spec holds at most kMaxRuns runs (runs × grid points).
inline constexpr std::size_t kMaxRuns = 100000;

struct Axis {
  std::string key;
  std::vector<Layer> points;       // one layer per value
  std::vector<std::string> texts;  // the values as YAML
};

/// The axes of `sweep` for a run resolved as `base` (seed {count: N} counts
/// from the run's seed).
std::vector<Axis> ExpandAxes(const std::vector<SweepAxis>& sweep, const Resolved& base);

/// The number of grid points; throws when `base_runs` runs of that many
/// points exceed kMaxRuns.
std::size_t GridSize(const std::vector<Axis>& axes, const std::vector<SweepAxis>& sweep,
                     std::size_t base_runs);

/// The value index on each axis of grid point `index`, last axis fastest.
std::vector<std::size_t> GridPoint(const std::vector<Axis>& axes, std::size_t index);

}  // namespace stewart::spec_detail
