#include "stewart/sim/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "stewart/control/reference_feedforward.h"
#include "stewart/estimation/estimator.h"
#include "stewart/model/kinematics.h"
#include "stewart/sim/actuator_lag.h"
#include "stewart/sim/sensors.h"
#include "stewart/sim/validity_monitor.h"

namespace stewart {
namespace {

std::string Format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

// The checks of a sample's truth that stop a run: a degenerate pose, a leg
// out of its stroke. Returns an ok status when the pose is fine.
Status CheckPose(const PlatformModel& model, const ScenarioConfig& config, const Vector12d& chi,
                    double t) {
  const Vector6d l = CalcLegLengths(model, chi.head<6>());
  const int shortest = [&] { Eigen::Index i; l.minCoeff(&i); return static_cast<int>(i); }();
  const int longest = [&] { Eigen::Index i; l.maxCoeff(&i); return static_cast<int>(i); }();
  if (!(l(shortest) > config.monitor.min_leg_length)) {
    return {StopReason::kPose, t, Format("leg %.0f length %.3g m is not positive (degenerate pose)",
                                     shortest + 1, l(shortest))};
  }
  if (l(shortest) < config.actuator.stroke_min) {
    return {StopReason::kStroke, t, Format("leg %.0f length %.6g m below the stroke range (%.6g m)",
                                       shortest + 1, l(shortest), config.actuator.stroke_min)};
  }
  if (l(longest) > config.actuator.stroke_max) {
    return {StopReason::kStroke, t, Format("leg %.0f length %.6g m above the stroke range (%.6g m)",
                                       longest + 1, l(longest), config.actuator.stroke_max)};
  }
  return {};
}

}  // namespace

long CountSamples(const ScenarioConfig& config) {
  // The last sample t_N = N·Δt may not pass the duration: N = ⌊duration/Δt⌋,
  // the ratio rounded first when within 1e-9 of an integer (0.3/0.001 is
  // 299.99999999999994 in floating point, yet 300 samples periods).
  const double ratio = config.duration / config.sample_period;
  long n = std::lround(ratio);
  if (static_cast<double>(n) > ratio + 1e-9 * std::max(1.0, ratio)) --n;
  return n + 1;
}

ClosedLoopResult RunClosedLoop(const ScenarioConfig& config, SampleSink* sink,
                               const std::atomic<bool>* cancel) {
  config.Validate();
  const PlatformModel model(config.platform);
  const double dt = config.sample_period;
  const long n_samples = CountSamples(config);
  const ExternalLoad load = config.force.MakeLoad(dt);
  const long nis_window_samples = std::max(1L, std::lround(config.monitor.nis_window / dt));
  const double u_limit = config.actuator.force_limit;

  Vector12d chi0 = Vector12d::Zero();
  chi0.head<6>() = model.home();
  if (!config.initial.pose.array().isNaN().all()) chi0.head<6>() = config.initial.pose;
  chi0.tail<6>() = config.initial.twist;
  CvodePlant plant(model, config.plant, chi0, 0.0);
  SensorSimulator sensors(model, config.sensors, config.seed);
  // The controller and the filter know the design model, the plant is `platform`.
  const PlatformModel design(config.DesignPlatform());
  const LinearController controller(design, config.controller);
  ActuatorLag actuator(config.actuator.time_constant, controller.u0());
  const ReferenceTrajectory reference(config.reference, controller.chi_ref().head<6>());

  ClosedLoopResult result;
  Status& status = result.status;
  long nis_run = 0;  // consecutive samples with the NIS above its limit
  Sample s;
  s.y = sensors.Measure(chi0, load.point(0.0));
  // initial.filter_from_truth: the filter starts from the true motion state.
  const Vector12d* initial_motion = config.initial.filter_from_truth ? &chi0 : nullptr;
  const auto estimator =
      MakeEstimator(design, config.estimator, config.sensors, s.y, dt, initial_motion);
  for (long k = 0; k < n_samples; ++k) {
    s.index = k;
    s.t = static_cast<double>(k) * dt;
    if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) {
      status = {StopReason::kInterrupted, s.t, "interrupted by a signal"};
      break;
    }
    s.chi = plant.state();
    s.r = load.point(s.t);
    if (status = CheckPose(model, config, s.chi, s.t); !status.ok()) break;
    if (status = CheckTrueValidity(model, config.monitor, s.chi.head<6>(), s.t); !status.ok()) break;
    if (k > 0) {
      s.y = sensors.Measure(s.chi, s.r);
      status = estimator->Predict(s.u, dt);  // with the u held over the last sample
      if (!status.ok()) {
        status.time = s.t;
        break;
      }
    }
    const EstimatorUpdate update = estimator->Update(s.y);
    s.x_hat = estimator->estimate();
    s.P = estimator->covariance();
    s.nis = update.nis;
    s.mode_probability = estimator->diagnostics().mode_probability;
    if (!update.status.ok()) {
      status = update.status;
      status.time = s.t;
      break;
    }
    if (status = CheckEstimateValidity(config.monitor, s.x_hat, s.t); !status.ok()) break;
    nis_run = s.nis > config.monitor.nis_limit ? nis_run + 1 : 0;
    if (nis_run >= nis_window_samples) {
      status = {StopReason::kFilter, s.t,
                Format("the filter diverged: NIS above %.6g for %.3g s (now %.3g)",
                       config.monitor.nis_limit, config.monitor.nis_window, s.nis)};
      break;
    }
    const ReferencePoint ref = reference.At(s.t);
    s.q_ref = ref.q;
    try {
      if (reference.holds()) {
        s.u = controller.Compute(s.x_hat, &s.u_ff);
      } else {
        s.u = controller.Compute(s.x_hat, ref.Chi(), &s.u_ff);
        if (config.controller.reference_feedforward) {
          s.u += CalcReferenceFeedforward(controller.model(), controller.u0(), ref.q, ref.twist,
                                          ref.acceleration);
        }
      }
    } catch (const std::runtime_error& e) {  // B(q̂) singular: the estimate is degenerate
      status = {StopReason::kPose, s.t, e.what()};
      break;
    }
    if (!s.u.allFinite()) {
      status = {StopReason::kController, s.t, "non-finite leg forces"};
      break;
    }
    s.saturated = (s.u.cwiseAbs().array() > u_limit).any();
    if (s.saturated) {
      s.u = s.u.cwiseMax(-u_limit).cwiseMin(u_limit);
      ++result.saturated_samples;
    }
    s.f = load.force(s.t);  // the paper's step: the vector exactly when k_on <= k < k_off
    if (sink != nullptr) sink->OnSample(s);
    ++result.samples;
    if (k + 1 < n_samples) {
      status = plant.Advance(static_cast<double>(k + 1) * dt, actuator.Hold(s.u, s.t), load);
      actuator.Advance(s.u, dt);
      if (!status.ok()) break;
    }
  }
  if (status.ok()) status.time = static_cast<double>(n_samples - 1) * dt;
  result.counters = plant.counters();
  return result;
}

}  // namespace stewart
