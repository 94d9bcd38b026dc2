#include "stewart/sim/sensors.h"

#include <cmath>
#include <limits>

#include "stewart/model/kinematics.h"

namespace stewart {

SensorSimulator::SensorSimulator(const PlatformModel& model, const SensorOptions& options,
                                 std::uint64_t seed)
    : model_(model), options_(options), generator_(seed) {
  options_.Validate();
}

Vector9d SensorSimulator::Measure(const Vector12d& chi, const Vector3d& r) {
  Vector9d y;
  y.segment<6>(measurement::kLegLengths) = CalcLegLengths(model_, chi.head<6>());
  y.segment<3>(measurement::kPoint) = r;
  for (int i = 0; i < 6; ++i) y(i) += options_.leg_length_std * normal_(generator_);
  for (int i = 6; i < 9; ++i) y(i) += options_.point_std * normal_(generator_);
  if (const double res = options_.leg_length_resolution; res > 0) {
    for (int i = 0; i < 6; ++i) y(i) = res * std::round(y(i) / res);
  }
  // An unmeasured point axis reads NaN (its draw is still taken, so the noise
  // of the other channels does not depend on sensors.point_axes).
  for (int a = 0; a < 3; ++a) {
    if (!options_.point_axes[a])
      y(measurement::kPoint + a) = std::numeric_limits<double>::quiet_NaN();
  }
  if (options_.delay == 0) return y;
  pending_.push_back(y);
  if (static_cast<long>(pending_.size()) > static_cast<long>(options_.delay) + 1)
    pending_.pop_front();
  return pending_.front();
}

}  // namespace stewart
