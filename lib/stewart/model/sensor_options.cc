#include "stewart/model/sensor_options.h"

#include <cmath>
#include <string>

#include "stewart/common/number_format.h"
#include "stewart/model/platform_model.h"

namespace stewart {

void SensorOptions::Validate() const {
  if (!std::isfinite(leg_length_std) || leg_length_std < 0) {
    throw InvalidParameter("sensors.leg_length_std",
                           "must be finite and >= 0, got " + FormatNumber(leg_length_std, 10));
  }
  if (!std::isfinite(point_std) || point_std < 0) {
    throw InvalidParameter("sensors.point_std",
                           "must be finite and >= 0, got " + FormatNumber(point_std, 10));
  }
  if (!std::isfinite(leg_length_resolution) || leg_length_resolution < 0) {
    throw InvalidParameter(
        "sensors.leg_length_resolution",
        "must be finite and >= 0 (0: none), got " + FormatNumber(leg_length_resolution, 10));
  }
  if (delay < 0) {
    throw InvalidParameter("sensors.delay",
                           "must be a whole number of samples >= 0, got " + std::to_string(delay));
  }
}

}  // namespace stewart
