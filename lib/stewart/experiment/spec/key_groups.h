// Building the key table (key_table.cc) group by group: the builders of one
// KeySpec of each kind and one function per group of keys, each appending
// its keys in file order. Internal to experiment/spec/.
#pragma once

#include <string>
#include <vector>

#include "stewart/experiment/spec/key_table.h"

namespace stewart::spec_detail {

using Keys = std::vector<KeySpec>;

KeySpec Key(std::string key, Kind kind, std::string unit, std::string meaning);
KeySpec Real(std::string key, std::string unit, std::string meaning, double* (*get)(Resolved&));
/// A number or null, which stands for `null_value` (NaN: a value taken from
/// elsewhere when the run is built).
KeySpec RealOrNull(std::string key, std::string unit, std::string meaning,
                   double* (*get)(Resolved&), double null_value);
/// A number where null (or .inf) means "none": infinity.
KeySpec RealOrNone(std::string key, std::string unit, std::string meaning,
                   double* (*get)(Resolved&));
KeySpec Reals(std::string key, int size, std::string unit, std::string meaning,
              double* (*get)(Resolved&));
KeySpec Int(std::string key, std::string unit, std::string meaning, int* (*get)(Resolved&));
KeySpec Bool(std::string key, std::string meaning, bool* (*get)(Resolved&));
/// A file name; null: none.
KeySpec File(std::string key, std::string meaning, std::string* (*get)(Resolved&));
/// One of `choices`, listed in the order of the enum's values.
KeySpec Choice(std::string key, std::string meaning, std::vector<std::string> choices,
               int (*get)(const Resolved&), void (*set)(Resolved&, int));
/// `k`, applying only while force.point.path is `path`.
KeySpec OnPointPath(PointPath path, KeySpec k);

/// One row of a table of number keys of a group: Real, or RealOrNone.
struct NumberKey {
  const char* name;  // after the group's prefix
  const char* unit;
  double* (*get)(Resolved&);
  const char* meaning;
  bool null_is_none = false;  // RealOrNone: null (or .inf) means none
};

/// The keys PREFIX + row.name, in the order of `rows`.
void AddNumbers(Keys& t, const std::string& prefix, const std::vector<NumberKey>& rows);

// keys_model.cc: the run, the platform and its design model, the plant, the
// controller.
void AddRunKeys(Keys& t);  // name, seed, duration, sample_period
void AddPlatformKeys(Keys& t);
void AddDesignKeys(Keys& t);  // design.*: copies of the platform.* keys already in `t`
void AddPlantKeys(Keys& t);
void AddControllerKeys(Keys& t);

// keys_estimation.cc: the estimator and the sensors.
void AddEstimatorKeys(Keys& t);
void AddSensorKeys(Keys& t);

// keys_scenario.cc: force, initial state, reference, actuator, monitor,
// metrics and output.
void AddForceKeys(Keys& t);         // the step and its point
void AddForceProfileKeys(Keys& t);  // ramp, oscillation, events, CSV profile
void AddInitialKeys(Keys& t);
void AddReferenceKeys(Keys& t);
void AddActuatorKeys(Keys& t);
void AddMonitorKeys(Keys& t);
void AddOutputKeys(Keys& t);  // metrics.steady_from, output.every

}  // namespace stewart::spec_detail
