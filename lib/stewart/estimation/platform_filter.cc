#include "stewart/estimation/platform_filter.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "stewart/estimation/jacobian_products.h"

namespace stewart {
namespace {

std::string Str(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// The six groups of NoiseStd with their field names and state offsets, so
// that validation and the diagonal matrices cannot disagree on the layout.
struct Group {
  const char* name;
  double NoiseStd::*member;
  int offset;
};
constexpr Group kGroups[] = {
    {"position", &NoiseStd::position, state::kPosition},
    {"angle", &NoiseStd::angle, state::kAngle},
    {"velocity", &NoiseStd::velocity, state::kVelocity},
    {"angular_velocity", &NoiseStd::angular_velocity, state::kAngularVelocity},
    {"force", &NoiseStd::force, state::kForce},
    {"point", &NoiseStd::point, state::kPoint},
};

Matrix18d DiagonalFromStd(const NoiseStd& std_dev) {
  Vector18d variance;
  for (const Group& g : kGroups)
    variance.segment<3>(g.offset).setConstant(std::pow(std_dev.*g.member, 2));
  return variance.asDiagonal();
}

double FilterSensorStd(double sigma) { return std::max(sigma, kMinFilterSensorStd); }

}  // namespace

void CheckPredictionSubsteps(int prediction_substeps) {
  if (prediction_substeps < 1) {
    throw InvalidParameter("estimator.prediction_substeps",
                           "must be >= 1, got " + std::to_string(prediction_substeps));
  }
}

void EstimatorOptions::Validate() const {
  for (const Group& g : kGroups) {
    const double v = process_std.*g.member;
    if (!std::isfinite(v) || v < 0) {
      throw InvalidParameter(std::string("estimator.process_std.") + g.name,
                             "must be finite and >= 0, got " + Str(v));
    }
  }
  for (const Group& g : kGroups) {
    const double v = initial_std.*g.member;
    const bool sentinel = g.member == &NoiseStd::point && v < 0;
    if (!std::isfinite(v) || (!(v > 0) && !sentinel)) {
      throw InvalidParameter(
          std::string("estimator.initial_std.") + g.name,
          std::string("must be finite and > 0") +
              (g.member == &NoiseStd::point ? " (or negative for the point's measurement std)"
                                            : "") +
              ", got " + Str(v));
    }
  }
  CheckPredictionSubsteps(prediction_substeps);
  auto positive = [](const char* field, double v) {
    if (!std::isfinite(v) || !(v > 0)) {
      throw InvalidParameter(field, "must be finite and > 0, got " + Str(v));
    }
  };
  positive("estimator.unmeasured_point_std", unmeasured_point_std);
  positive("estimator.bias.initial_std", bias.initial_std);
  if (!std::isfinite(bias.process_std) || bias.process_std < 0) {
    throw InvalidParameter("estimator.bias.process_std",
                           "must be finite and >= 0 (0: no bias), got " + Str(bias.process_std));
  }
  positive("estimator.mh.onset_force_std", mh.onset_force_std);
  for (const auto& [field, v] :
       {std::pair<const char*, double>{"estimator.sensors.leg_length_std", believed.leg_length_std},
        {"estimator.sensors.point_std", believed.point_std},
        {"estimator.sensors.leg_length_resolution", believed.leg_length_resolution},
        {"estimator.sensors.delay", believed.delay},
        {"estimator.actuator.time_constant", believed.time_constant}}) {
    if (!std::isnan(v) && !(std::isfinite(v) && v >= 0)) {
      throw InvalidParameter(field,
                             "must be finite and >= 0 (or null: the true value), got " + Str(v));
    }
  }
  if (!std::isnan(believed.delay) && believed.delay != std::floor(believed.delay)) {
    throw InvalidParameter("estimator.sensors.delay",
                           "must be a whole number of samples (or null: the true sensors.delay), "
                           "got " +
                               Str(believed.delay));
  }
  for (const auto& [field, rate] :
       {std::pair<const char*, double>{"estimator.mh.onset_rate", mh.onset_rate},
        {"estimator.mh.release_rate", mh.release_rate},
        {"estimator.mh.onset_lag", mh.onset_lag}}) {
    if (!std::isfinite(rate) || rate < 0) {
      throw InvalidParameter(field, "must be finite and >= 0, got " + Str(rate));
    }
  }
}

SensorOptions BelievedSensors(const SensorOptions& truth,
                              const EstimatorOptions::Beliefs& believed) {
  SensorOptions s = truth;
  const auto take = [](double belief, double* value) {
    if (!std::isnan(belief)) *value = belief;
  };
  take(believed.leg_length_std, &s.leg_length_std);
  take(believed.point_std, &s.point_std);
  take(believed.leg_length_resolution, &s.leg_length_resolution);
  if (!std::isnan(believed.delay)) s.delay = static_cast<int>(believed.delay);
  return s;
}

double BelievedTimeConstant(double time_constant, const EstimatorOptions::Beliefs& believed) {
  return std::isnan(believed.time_constant) ? time_constant : believed.time_constant;
}

PlatformFilterModel::PlatformFilterModel(const PlatformModel& model, int prediction_substeps,
                                         std::array<bool, 3> point_axes)
    : model_(model),
      substeps_(prediction_substeps),
      point_axes_(point_axes),
      all_axes_(point_axes[0] && point_axes[1] && point_axes[2]) {
  CheckPredictionSubsteps(prediction_substeps);
}

Vector18d PlatformFilterModel::Predict(const Vector18d& x, const Vector6d& u, double dt,
                                       Matrix18d* Phi) const {
  if (!std::isfinite(dt) || !(dt > 0)) {
    throw std::invalid_argument("PlatformFilterModel::Predict: dt must be finite and > 0, got " +
                                Str(dt));
  }
  const double h = dt / substeps_;
  Vector18d x_end = x;
  const bool known = (known_force_.array() != 0.0).any();
  Vector18d k1 = CalcAugmentedStateDerivative(model_, x, u);
  if (Phi != nullptr) {
    // A = J_xdot_x = [J_chidot_x; 0] (ḟ = ṙ = 0; doc/model.md "Extended
    // Kalman filter", eqs 32–36), so with M = AΔt = [M₁; 0] (M₁ = J_chidot_x Δt,
    // 12×18) and M₁₁ its left 12×12 block, M^k = [M₁₁^(k−1) M₁; 0] and the
    // series is
    //   Φ = I + [(I + M₁₁/2 + M₁₁²/6) M₁; 0]:
    // one 12×12×12 and one 12×12×18 product instead of two 18×18×18 ones.
    const Matrix12x18d M1 =
        CalcClosedFormJ_chidot_x(model_, x.head<state::kPlantSize>(), u,
                                 x.segment<3>(state::kForce), x.segment<3>(state::kPoint)) *
        dt;
    // Without M's structural zeros (jacobian_products.h).
    Phi->setIdentity();
    Phi->topRows<state::kPlantSize>() += internal::SeriesTimesMotionJacobian(M1);
  }
  if (known) {
    // A constant force in W adds a constant to ẗ: the Jacobian is unchanged.
    const Vector3d acceleration = known_force_ / model_.mass();
    const auto derivative = [&](const Vector18d& at) {
      Vector18d x_dot = CalcAugmentedStateDerivative(model_, at, u);
      x_dot.segment<3>(state::kVelocity) += acceleration;
      return x_dot;
    };
    k1.segment<3>(state::kVelocity) += acceleration;
    for (int n = 0; n < substeps_; ++n) {
      if (n > 0) k1 = derivative(x_end);
      const Vector18d k2 = derivative(x_end + 0.5 * h * k1);
      const Vector18d k3 = derivative(x_end + 0.5 * h * k2);
      const Vector18d k4 = derivative(x_end + h * k3);
      x_end += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return x_end;
  }
  for (int n = 0; n < substeps_; ++n) {
    if (n > 0) k1 = CalcAugmentedStateDerivative(model_, x_end, u);
    const Vector18d k2 = CalcAugmentedStateDerivative(model_, x_end + 0.5 * h * k1, u);
    const Vector18d k3 = CalcAugmentedStateDerivative(model_, x_end + 0.5 * h * k2, u);
    const Vector18d k4 = CalcAugmentedStateDerivative(model_, x_end + h * k3, u);
    x_end += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x_end;
}

Vector9d PlatformFilterModel::Measure(const Vector18d& x, Matrix9x18d* H) const {
  Vector9d y = H != nullptr ? CalcMeasurementAndJacobian(model_, x, H) : CalcMeasurement(model_, x);
  if (!all_axes_) {
    for (int a = 0; a < 3; ++a) {
      if (point_axes_[a]) continue;
      y(measurement::kPoint + a) = 0;
      if (H != nullptr) H->row(measurement::kPoint + a).setZero();
    }
  }
  return y;
}

Vector9d FilterInput(const Vector9d& y, const std::array<bool, 3>& point_axes) {
  Vector9d out = y;
  for (int a = 0; a < 3; ++a) {
    if (!point_axes[a]) out(measurement::kPoint + a) = 0;
  }
  return out;
}

bool MeasuredFinite(const Vector9d& y, const std::array<bool, 3>& point_axes) {
  return FilterInput(y, point_axes).allFinite();
}

Matrix18d CalcProcessNoiseCovariance(const EstimatorOptions& estimator) {
  return DiagonalFromStd(estimator.process_std);
}

Matrix18d CalcInitialCovariance(const EstimatorOptions& estimator, const SensorOptions& sensors) {
  NoiseStd initial = estimator.initial_std;
  if (initial.point < 0) initial.point = FilterSensorStd(sensors.point_std);
  Matrix18d P0 = DiagonalFromStd(initial);
  for (int a = 0; a < 3; ++a) {
    if (!sensors.point_axes[a]) {
      P0(state::kPoint + a, state::kPoint + a) = std::pow(estimator.unmeasured_point_std, 2);
    }
  }
  return P0;
}

Matrix9d CalcMeasurementNoiseCovariance(const SensorOptions& sensors) {
  Vector9d variance;
  const double q = sensors.leg_length_resolution;
  variance.segment<kLegs>(measurement::kLegLengths)
      .setConstant(std::pow(FilterSensorStd(sensors.leg_length_std), 2) + q * q / 12);
  variance.segment<3>(measurement::kPoint)
      .setConstant(std::pow(FilterSensorStd(sensors.point_std), 2));
  return variance.asDiagonal();
}

PlatformEkf MakePlatformEkf(const PlatformModel& model, const EstimatorOptions& estimator,
                            const SensorOptions& sensors, const Vector9d& first_measurement) {
  estimator.Validate();
  sensors.Validate();
  if (!MeasuredFinite(first_measurement, sensors.point_axes)) {
    throw InvalidParameter("first_measurement", "must be finite");
  }
  Vector18d x0 = Vector18d::Zero();
  x0.segment<6>(state::kPose) = model.home();
  x0.segment<3>(state::kPoint) =
      FilterInput(first_measurement, sensors.point_axes).segment<3>(measurement::kPoint);
  return PlatformEkf(PlatformFilterModel(model, estimator.prediction_substeps, sensors.point_axes),
                     x0, CalcInitialCovariance(estimator, sensors),
                     CalcProcessNoiseCovariance(estimator),
                     CalcMeasurementNoiseCovariance(sensors));
}

}  // namespace stewart
