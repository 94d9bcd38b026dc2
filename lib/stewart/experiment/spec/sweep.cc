#include "stewart/experiment/spec/sweep.h"

#include <cstdint>
#include <utility>

#include "stewart/experiment/spec/decode.h"
#include "stewart/experiment/spec/did_you_mean.h"
#include "stewart/experiment/spec/serialise.h"

namespace stewart::spec_detail {
namespace {

/// seed: {count: N}: the seeds base, base + 1, …, base + N − 1.
void AddSeedCount(const SweepAxis& s, const std::string& dotted, const Location& values_location,
                  const Resolved& base, Axis& axis) {
  CheckMapKeys(s.values, dotted, *s.source);
  const YAML::Node count = s.values["count"];
  if (s.values.size() != 1 || !count.IsDefined()) {
    Fail(values_location, dotted, "expected a list of seeds or {count: N}");
  }
  const Location count_location = LocationOf(count, *s.source);
  const long long n = DecodeInteger(count, dotted + ".count", count_location);
  if (n > static_cast<long long>(kMaxRuns))
    Fail(count_location, dotted + ".count",
         "at most " + std::to_string(kMaxRuns) + " runs per spec, got " + count.Scalar());
  if (n < 1)
    Fail(count_location, dotted + ".count", "must be a positive integer, got " + count.Scalar());
  for (long long i = 0; i < n; ++i) {
    const std::string seed = std::to_string(base.config.seed + static_cast<std::uint64_t>(i));
    Layer point;
    Put(point, "seed", Leaf{YAML::Node(seed), count, s.source});
    axis.points.push_back(point);
    axis.texts.push_back(seed);
  }
}

/// A list of values, each flattened as the value of the axis's key.
void AddValues(const SweepAxis& s, const std::string& dotted, const Location& values_location,
               Axis& axis) {
  if (!s.values.IsSequence() || s.values.size() == 0) {
    Fail(values_location, dotted,
         "expected a non-empty sequence of values" +
             std::string(s.key == "seed" ? " or {count: N}" : "") + ", got " +
             (s.values.IsSequence() ? "an empty sequence" : Describe(s.values)));
  }
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    Layer point;
    Flatten(s.values[i], nullptr, s.key, s.source, point);
    axis.points.push_back(point);
    axis.texts.push_back(EmitFlow(s.values[i]));
  }
}

}  // namespace

std::vector<Axis> ExpandAxes(const std::vector<SweepAxis>& sweep, const Resolved& base) {
  std::vector<Axis> axes;
  for (const SweepAxis& s : sweep) {
    const std::string dotted = "sweep." + s.key;
    if (s.key == "name" || s.key == "runs" || s.key == "sweep") {
      Fail(s.key_location, dotted, "'" + s.key + "' cannot be swept");
    }
    if (!FindLeaf(s.key) && !IsMapKey(s.key)) {
      Fail(s.key_location, dotted, "unknown key; did you mean '" + Suggest(s.key, false) + "'?");
    }
    Axis axis;
    axis.key = s.key;
    const Location values_location =
        s.values.IsNull() ? s.key_location : LocationOf(s.values, *s.source);
    if (s.key == "seed" && s.values.IsMap()) {
      AddSeedCount(s, dotted, values_location, base, axis);
    } else {
      AddValues(s, dotted, values_location, axis);
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

std::size_t GridSize(const std::vector<Axis>& axes, const std::vector<SweepAxis>& sweep,
                     std::size_t base_runs) {
  std::size_t total = 1;
  for (std::size_t k = 0; k < axes.size(); ++k) {
    total *= axes[k].points.size();      // total <= kMaxRuns before: no overflow
    if (total > kMaxRuns / base_runs) {  // every base run has the same grid
      Fail(
          sweep[k].key_location, "sweep." + axes[k].key,
          "too many runs: at most " + std::to_string(kMaxRuns) + " per spec (runs × sweep points)");
    }
  }
  return total;
}

std::vector<std::size_t> GridPoint(const std::vector<Axis>& axes, std::size_t index) {
  std::vector<std::size_t> digit(axes.size());
  for (std::size_t k = axes.size(); k-- > 0;) {
    digit[k] = index % axes[k].points.size();
    index /= axes[k].points.size();
  }
  return digit;
}

}  // namespace stewart::spec_detail
