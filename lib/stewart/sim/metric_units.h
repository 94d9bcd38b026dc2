// The unit of every metric of a run (sim/metrics.h): the one table that the
// trace's `metrics` datasets, the `/summary` table's units and the CSV
// export read. A metric without an entry here is a programming error,
// caught by tests/sim/metric_units_test.cc for every Metrics::Named() name.
#pragma once

#include <string>

namespace stewart {

/// The unit of the Metrics::Named() entry `name` ("m", "rad", "s", "N",
/// "rad/s", "1" for counts and ratios). Throws std::logic_error for a name
/// without a unit.
const std::string& MetricUnit(const std::string& name);

/// The unit of every IntegratorCounters::Named() entry: "1" (counts).
inline constexpr char kCounterUnit[] = "1";

}  // namespace stewart
