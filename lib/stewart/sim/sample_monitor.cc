#include "stewart/sim/sample_monitor.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "stewart/common/number_format.h"
#include "stewart/model/kinematics.h"
#include "stewart/sim/validity_monitor.h"

namespace stewart {

namespace {

// A window of `seconds` in whole samples, at least one.
long WindowSamples(double seconds, double sample_period) {
  return std::max(1L, std::lround(seconds / sample_period));
}

}  // namespace

double DivergenceForceBound(const ScenarioConfig& config, const ExternalLoad& load,
                            long n_samples) {
  if (!std::isnan(config.monitor.divergence_force)) return config.monitor.divergence_force;
  double largest = 0;
  for (long k = 0; k < n_samples; ++k) {
    largest = std::max(largest, load.force(static_cast<double>(k) * config.sample_period).norm());
  }
  const PlatformParameters& design = config.DesignPlatform();
  return 10.0 * (design.mass * design.gravity + largest);
}

SampleMonitor::SampleMonitor(const PlatformModel& model, const ScenarioConfig& config,
                             const std::atomic<bool>* cancel, double force_bound)
    : model_(model),
      monitor_(config.monitor),
      stroke_min_(config.actuator.stroke_min),
      stroke_max_(config.actuator.stroke_max),
      force_bound_(force_bound),
      nis_window_samples_(WindowSamples(config.monitor.nis_window, config.sample_period)),
      divergence_window_samples_(
          WindowSamples(config.monitor.divergence_window, config.sample_period)),
      cancel_(cancel) {}

Status SampleMonitor::CheckInterruption(double t) const {
  if (cancel_ == nullptr || !cancel_->load(std::memory_order_relaxed)) return {};
  return {StopReason::kInterrupted, t, "interrupted by a signal"};
}

Status SampleMonitor::CheckTruth(const Sample& s) const {
  const Vector6d l = CalcLegLengths(model_, s.chi.head<6>());
  Eigen::Index shortest = 0, longest = 0;
  l.minCoeff(&shortest);
  l.maxCoeff(&longest);
  const std::string leg_short = "leg " + std::to_string(shortest + 1) + " length ";
  if (!(l(shortest) > monitor_.min_leg_length)) {
    return {StopReason::kPose, s.t,
            leg_short + FormatNumber(l(shortest), 3) + " m is not positive (degenerate pose)"};
  }
  if (l(shortest) < stroke_min_) {
    return {StopReason::kStroke, s.t,
            leg_short + FormatNumber(l(shortest), 6) + " m below the stroke range (" +
                FormatNumber(stroke_min_, 6) + " m)"};
  }
  if (l(longest) > stroke_max_) {
    return {StopReason::kStroke, s.t,
            "leg " + std::to_string(longest + 1) + " length " + FormatNumber(l(longest), 6) +
                " m above the stroke range (" + FormatNumber(stroke_max_, 6) + " m)"};
  }
  return CheckTrueValidity(model_, monitor_, s.chi.head<6>(), s.t);
}

Status SampleMonitor::CheckFilter(Status filter, double t) {
  if (!filter.ok()) filter.time = t;
  return filter;
}

Status SampleMonitor::CheckEstimate(const Sample& s) {
  if (Status chart = CheckEstimateValidity(monitor_, s.x_hat, s.t); !chart.ok()) return chart;
  const double force = s.x_hat.segment<3>(state::kForce).norm();
  const bool missed = s.leg_innovation > monitor_.divergence_innovation;
  const bool runaway = force > force_bound_;
  divergence_run_ = missed || runaway ? divergence_run_ + 1 : 0;
  if (divergence_run_ >= divergence_window_samples_) {
    const std::string what = missed ? "its prediction missed a measured leg by " +
                                          FormatNumber(s.leg_innovation, 3) + " m (bound " +
                                          FormatNumber(monitor_.divergence_innovation, 3) + " m)"
                                    : "|f̂| = " + FormatNumber(force, 4) + " N (bound " +
                                          FormatNumber(force_bound_, 4) + " N)";
    return {StopReason::kFilter, s.t,
            "the filter diverged: " + what + " for " + FormatNumber(monitor_.divergence_window, 3) +
                " s"};
  }
  nis_run_ = s.nis > monitor_.nis_limit ? nis_run_ + 1 : 0;
  if (nis_run_ < nis_window_samples_) return {};
  return {StopReason::kFilter, s.t,
          "the filter is inconsistent (monitor.nis_limit): NIS above " +
              FormatNumber(monitor_.nis_limit, 6) + " for " + FormatNumber(monitor_.nis_window, 3) +
              " s (now " + FormatNumber(s.nis, 3) + ")"};
}

Status SampleMonitor::CheckControl(const Sample& s) {
  if (s.u.allFinite()) return {};
  return {StopReason::kController, s.t, "non-finite leg forces"};
}

}  // namespace stewart
