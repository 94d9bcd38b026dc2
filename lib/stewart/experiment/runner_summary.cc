#include "stewart/experiment/runner_summary.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

#include "stewart/sim/metric_units.h"

namespace stewart::runner {
namespace {

// How a swept key's values are stored in `/summary`: as integers when every
// value of the whole experiment is an integer literal, as numbers when every
// value is a finite number, else as their YAML text (vectors, strings).
enum class SweptKind { kInteger, kNumber, kText };

bool ParseInteger(const std::string& text, std::int64_t* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || end != text.c_str() + text.size()) return false;
  *value = v;
  return true;
}

bool ParseNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

const std::string* SweptValue(const RunSpec& run, const std::string& key) {
  const auto it = std::find_if(run.swept_values.begin(), run.swept_values.end(),
                               [&](const auto& kv) { return kv.first == key; });
  return it == run.swept_values.end() ? nullptr : &it->second;
}

SweptKind KindOf(const ExperimentSpec& spec, const std::string& key) {
  SweptKind kind = SweptKind::kInteger;
  for (const RunSpec& run : spec.runs) {
    const std::string* text = SweptValue(run, key);
    std::int64_t i = 0;
    double d = 0;
    if (text == nullptr) return SweptKind::kText;
    if (kind == SweptKind::kInteger && !ParseInteger(*text, &i)) kind = SweptKind::kNumber;
    if (kind == SweptKind::kNumber && !ParseNumber(*text, &d)) return SweptKind::kText;
  }
  return kind;
}

// Metrics that count samples go into integer columns of `/summary`.
bool IsCountMetric(const std::string& name) { return name == "saturated_samples"; }

// The unit of a swept key (`stewart-run keys`), one entry of the ", "-separated
// units attribute: a vector key's "m, rad" becomes "m; rad"; a number
// without a unit (seed) is "1", a text without one "".
std::string SweptUnit(const std::string& key, SweptKind kind) {
  const std::optional<std::string> documented = SpecKeyUnit(key);
  if (!documented) return "";
  std::string unit = documented->empty() && kind != SweptKind::kText ? "1" : *documented;
  for (std::size_t at = unit.find(", "); at != std::string::npos; at = unit.find(", ", at)) {
    unit.replace(at, 2, "; ");
  }
  return unit;
}

}  // namespace

SummaryTable SweepSummary(const ExperimentSpec& spec, const std::vector<const RunSpec*>& runs,
                          const std::vector<RunOutcome>& outcomes) {
  SummaryTable table;
  auto add = [&](std::vector<std::string>* kind, const std::string& name, const std::string& unit) {
    kind->push_back(name);
    table.order.push_back(name);
    table.units.push_back(unit);
  };
  add(&table.string_columns, "run", "");
  add(&table.string_columns, "base_run", "");
  std::vector<SweptKind> kinds;
  for (const std::string& key : spec.sweep_keys) {
    kinds.push_back(KindOf(spec, key));
    add(kinds.back() == SweptKind::kText      ? &table.string_columns
        : kinds.back() == SweptKind::kInteger ? &table.integer_columns
                                              : &table.number_columns,
        key, SweptUnit(key, kinds.back()));
  }
  add(&table.integer_columns, "sweep_index", "1");
  add(&table.integer_columns, "status_ok", "1");
  for (const auto& [name, value] : Metrics{}.Named()) {
    add(IsCountMetric(name) ? &table.integer_columns : &table.number_columns, name,
        MetricUnit(name));
  }
  for (const auto& [name, value] : IntegratorCounters{}.Named()) {
    add(&table.integer_columns, name, kCounterUnit);
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunSpec& run = *runs[i];
    const RunOutcome& outcome = outcomes[i];
    std::vector<std::string> strings = {run.name, run.base_run};
    std::vector<double> numbers;
    std::vector<std::int64_t> integers;
    for (std::size_t k = 0; k < spec.sweep_keys.size(); ++k) {
      const std::string* text = SweptValue(run, spec.sweep_keys[k]);
      std::int64_t n = 0;
      double d = 0;
      if (kinds[k] == SweptKind::kText) strings.push_back(text == nullptr ? "" : *text);
      if (kinds[k] == SweptKind::kInteger && ParseInteger(*text, &n)) integers.push_back(n);
      if (kinds[k] == SweptKind::kNumber && ParseNumber(*text, &d)) numbers.push_back(d);
    }
    integers.push_back(run.sweep_index);
    integers.push_back(outcome.status.ok() ? 1 : 0);
    const auto named =
        outcome.stored_metrics.empty() ? outcome.metrics.Named() : outcome.stored_metrics;
    for (const auto& [name, value] : named) {
      if (IsCountMetric(name)) {
        integers.push_back(std::isfinite(value) ? static_cast<std::int64_t>(value) : -1);
      } else {
        numbers.push_back(value);
      }
    }
    if (outcome.stored_counters.empty()) {
      for (const auto& [name, value] : outcome.counters.Named()) integers.push_back(value);
    } else {
      for (const auto& [name, value] : outcome.stored_counters) integers.push_back(value);
    }
    table.strings.push_back(std::move(strings));
    table.numbers.push_back(std::move(numbers));
    table.integers.push_back(std::move(integers));
  }
  return table;
}

}  // namespace stewart::runner
