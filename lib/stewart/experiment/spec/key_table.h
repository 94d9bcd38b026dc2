// The key table: every leaf key of the spec, in file order, with its kind,
// unit, meaning and where its value lives in a run being resolved. Decoding,
// serialising, the key documentation and "did you mean" all read it.
// Internal to experiment/spec/.
#pragma once

#include <array>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "stewart/sim/scenario.h"

namespace stewart::spec_detail {

/// A run being resolved: the config plus the keys that are not part of it.
struct Resolved {
  std::string name = "experiment";
  ScenarioConfig config;
  int output_every = 1;
};

// kPath: a file name or null (none); kEvents: the list of force.events;
// kAxes: a subset of [x, y, z].
enum class Kind {
  kText,
  kBool,
  kReal,
  kRealOrNull,
  kReals,
  kUnsigned,
  kInt,
  kChoice,
  kPath,
  kEvents,
  kAxes
};
enum class PointPath { kAny, kFixed, kCircle };

struct KeySpec {
  std::string key;
  Kind kind = Kind::kReal;
  std::string unit;
  std::string meaning;
  int size = 1;                               // kReal, kRealOrNull: 1; kReals: N
  double* (*reals)(Resolved&) = nullptr;      // kReal, kRealOrNull, kReals
  double null_value = 0;                      // kRealOrNull: the value null stands for
  bool nullable = false;                      // kReals: null stands for all NaN
  bool reject_negative = false;               // kRealOrNull: a negative number is an error
  std::string* (*text)(Resolved&) = nullptr;  // kText, kPath
  bool* (*flag)(Resolved&) = nullptr;         // kBool
  std::uint64_t* (*unsigned_value)(Resolved&) = nullptr;  // kUnsigned
  int* (*integer)(Resolved&) = nullptr;                   // kInt
  std::vector<std::string> choices;                       // kChoice, by enum value
  int (*get_choice)(const Resolved&) = nullptr;
  void (*set_choice)(Resolved&, int) = nullptr;
  PointPath applies = PointPath::kAny;  // force.point keys of one path only
  bool design = false;  // a design.* key: `reals` etc. address config.platform of a view (below)
  std::array<bool, 3>* (*axes)(Resolved&) = nullptr;  // kAxes: a subset of [x, y, z]
};

inline constexpr char kPointPathKey[] = "force.point.path";
inline constexpr char kPointPrefix[] = "force.point.";

/// Every leaf key, in file order.
const std::vector<KeySpec>& KeyTable();

/// The leaf `key` (dotted), or null.
const KeySpec* FindLeaf(const std::string& key);

/// The keys that name maps of leaves ("platform", "estimator.process_std", …).
const std::set<std::string>& MapKeys();

/// A map key, or "" (the whole document).
bool IsMapKey(const std::string& key);

/// The name of the current value of the kChoice key `spec` in `r`.
std::string ChoiceName(const KeySpec& spec, const Resolved& r);

/// The force.point keys that apply to the config's path.
PointPath PointPathOf(const ScenarioConfig& config);

/// A design.* key reads and writes the platform of a view whose platform is
/// the run's design model (the platform until a design key is given):
/// `AsPlatformKey(spec)` on `DesignView(r)`, then copied back to r.config.design.
KeySpec AsPlatformKey(const KeySpec& spec);
Resolved DesignView(const Resolved& r);

}  // namespace stewart::spec_detail
