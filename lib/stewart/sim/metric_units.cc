#include "stewart/sim/metric_units.h"

#include <map>
#include <stdexcept>

namespace stewart {

const std::string& MetricUnit(const std::string& name) {
  static const std::map<std::string, std::string> kUnits = {
      {"peak_z", "m"},
      {"peak_theta_y", "rad"},
      {"peak_angle", "rad"},
      {"rms_position_error", "m"},
      {"rms_angle_error", "rad"},
      {"force_settle_time", "s"},
      {"rms_force_error", "N"},
      {"rms_angular_velocity_error", "rad/s"},
      {"mean_nees", "1"},
      {"steady_angle_error", "rad"},
      {"saturated_samples", "1"},
      {"rms_tracking_position_error", "m"},
      {"rms_tracking_angle_error", "rad"},
      {"detection_delay", "s"},
      {"false_alarms", "1"},
      {"steady_force_error", "N"},
      {"peak_z_onset", "m"},
      {"peak_z_release", "m"},
      {"steady_position_error", "m"},
      {"mode_switches", "1"},
      {"mean_nis", "1"},
      {"nis_above_999", "1"},
  };
  const auto it = kUnits.find(name);
  if (it == kUnits.end()) {
    throw std::logic_error("metric '" + name + "' has no unit: add it to sim/metric_units.cc");
  }
  return it->second;
}

}  // namespace stewart
