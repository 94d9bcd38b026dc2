#include "stewart/experiment/consistency_warning.h"

#include <cmath>
#include <limits>

#include "stewart/common/number_format.h"

namespace stewart {
namespace {

// The metric `name` of a run, fresh or resumed; NaN when absent.
double MetricOf(const RunOutcome& run, const std::string& name) {
  if (run.resumed) {
    for (const auto& [stored, value] : run.stored_metrics) {
      if (stored == name) return value;
    }
    return std::numeric_limits<double>::quiet_NaN();
  }
  for (const auto& [named, value] : run.metrics.Named()) {
    if (named == name) return value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::optional<std::string> InconsistencyWarning(const std::vector<RunOutcome>& runs) {
  const RunOutcome* first = nullptr;
  std::size_t count = 0;
  for (const RunOutcome& run : runs) {
    if (!run.status.ok() || !(MetricOf(run, "nis_above_999") > kInconsistentNisFraction)) continue;
    if (first == nullptr) first = &run;
    ++count;
  }
  if (first == nullptr) return std::nullopt;
  std::string line = count == 1 ? "run '" + first->name + "'"
                                : std::to_string(count) + " of " + std::to_string(runs.size()) +
                                      " runs (the first '" + first->name + "')";
  line +=
      ": the filter is inconsistent: " + FormatNumber(100 * MetricOf(*first, "nis_above_999"), 3) +
      " % of its NIS above χ²'s 99.9 % quantile (0.1 % expected, warned above " +
      FormatNumber(100 * kInconsistentNisFraction, 3) + " %), mean NIS " +
      FormatNumber(MetricOf(*first, "mean_nis"), 4) +
      ": its covariance understates its errors (a model error, or sensors it is not told "
      "about; doc/model.md \"Divergence and consistency\")";
  return line;
}

}  // namespace stewart
