#include "stewart/sim/closed_loop.h"

#include <cmath>

#include "stewart/sim/sensors.h"

namespace stewart {

long CountSamples(const ScenarioConfig& config) {
  return std::lround(config.duration / config.sample_period) + 1;
}

ClosedLoopResult RunClosedLoop(const ScenarioConfig& config, SampleSink* sink,
                               const std::atomic<bool>* cancel) {
  config.Validate();
  const PlatformModel model(config.platform);
  const double dt = config.sample_period;
  const long n_samples = CountSamples(config);
  const ExternalLoad load = config.force.MakeLoad(dt);
  const long k_on = config.force.OnSample(dt), k_off = config.force.OffSample(dt);

  Vector12d chi0 = Vector12d::Zero();
  chi0.head<6>() = model.home();
  CvodePlant plant(model, config.plant, chi0, 0.0);
  SensorSimulator sensors(model, config.sensors, config.seed);
  const LinearController controller(model, config.controller);

  ClosedLoopResult result;
  Sample s;
  s.y = sensors.Measure(chi0, load.point(0.0));
  PlatformEkf ekf = MakePlatformEkf(model, config.estimator, config.sensors, s.y);
  for (long k = 0; k < n_samples; ++k) {
    if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) {
      result.status = {false, static_cast<double>(k) * dt, "interrupted", "interrupted by a signal"};
      break;
    }
    s.index = k;
    s.t = static_cast<double>(k) * dt;
    s.chi = plant.state();
    s.r = load.point(s.t);
    if (k > 0) {
      s.y = sensors.Measure(s.chi, s.r);
      if (!ekf.Predict(s.u, dt)) {  // with the u held over the last sample
        result.status = {false, s.t, "filter", "the filter prediction became non-finite"};
        break;
      }
    }
    const auto update = ekf.Update(s.y);
    if (!update.ok) {
      result.status = {false, s.t, "filter", "the filter update failed (innovation covariance "
                                             "not positive definite or non-finite values)"};
      break;
    }
    s.x_hat = ekf.state();
    s.P = ekf.covariance();
    s.nis = update.nis;
    s.u = controller.Compute(s.x_hat, &s.u_ff);
    s.f = (k >= k_on && k < k_off) ? config.force.vector : Vector3d::Zero();
    if (!s.u.allFinite()) {
      result.status = {false, s.t, "controller", "non-finite leg forces"};
      break;
    }
    if (sink != nullptr) sink->OnSample(s);
    ++result.samples;
    if (k + 1 < n_samples) {
      const PlantStatus ps = plant.Advance(static_cast<double>(k + 1) * dt, s.u, load);
      if (!ps.ok) {
        result.status = {false, ps.time, "plant", ps.flag_name + ": " + ps.message};
        break;
      }
    }
  }
  if (result.status.ok) result.status.time = static_cast<double>(n_samples - 1) * dt;
  result.counters = plant.counters();
  return result;
}

}  // namespace stewart
