#include "stewart/sim/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "stewart/control/reference_feedforward.h"
#include "stewart/estimation/latency_compensation.h"
#include "stewart/estimation/motion_nees.h"
#include "stewart/sim/filter_sample.h"

namespace stewart {
namespace {

const ScenarioConfig& Validated(const ScenarioConfig& config) {
  config.Validate();
  return config;
}

// The true initial state: initial.pose (default: home) and initial.twist.
Vector12d InitialTruth(const PlatformModel& model, const InitialState& initial) {
  Vector12d chi0 = Vector12d::Zero();
  chi0.head<6>() = model.home();
  if (!initial.pose.array().isNaN().all()) chi0.head<6>() = initial.pose;
  chi0.tail<6>() = initial.twist;
  return chi0;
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

ClosedLoop::ClosedLoop(const ScenarioConfig& config, const std::atomic<bool>* cancel)
    : config_(Validated(config)),
      model_(config_.platform),
      design_(config_.DesignPlatform()),
      dt_(config_.sample_period),
      n_samples_(CountSamples(config_)),
      load_(config_.force.MakeLoad(dt_)),
      plant_(model_, config_.plant, InitialTruth(model_, config_.initial), 0.0),
      sensors_(model_, config_.sensors, config_.seed),
      controller_(design_, config_.controller),
      actuator_(config_.actuator.time_constant, controller_.u0()),
      reference_(config_.reference, controller_.chi_ref().head<6>()),
      monitor_(model_, config_, cancel, DivergenceForceBound(config_, load_, n_samples_)) {
  const Vector12d chi0 = plant_.state();
  s_.y = sensors_.Measure(chi0, load_.point(0.0));
  // initial.filter_from_truth: the filter starts from the true motion state.
  // It believes estimator.sensors.* and estimator.actuator.* (default: the truth's).
  estimator_ = MakeBelievingEstimator(design_, config_.estimator, config_.sensors,
                                      config_.actuator.time_constant, controller_.u0(), s_.y, dt_,
                                      config_.initial.filter_from_truth ? &chi0 : nullptr);
}

const Status& ClosedLoop::Step() {
  if (done()) throw std::logic_error("ClosedLoop::Step: the run is over");
  AdvancePlant();
  Sense();
  Estimate();
  return Control();
}

void ClosedLoop::Enter(Part part) {
  if (part != next_ || samples_ == n_samples_) {
    throw std::logic_error(
        "ClosedLoop: the parts of a sample are AdvancePlant, Sense, Estimate, "
        "Control, in this order, until done()");
  }
  next_ =
      part == Part::kControl ? Part::kAdvancePlant : static_cast<Part>(static_cast<int>(part) + 1);
}

const Status& ClosedLoop::Stop(Status status) {
  status_ = std::move(status);
  return status_;
}

const Status& ClosedLoop::AdvancePlant() {
  if (!status_.ok()) return status_;
  Enter(Part::kAdvancePlant);
  if (samples_ == 0) return status_;
  // u_{k−1} (in the sample still) over [t_{k−1}, t_k), through the actuator lag.
  const double t1 = static_cast<double>(samples_) * dt_;
  Status plant = plant_.Advance(t1, actuator_.Hold(s_.u, s_.t), load_);
  actuator_.Advance(s_.u, dt_);
  return plant.ok() ? status_ : Stop(std::move(plant));
}

const Status& ClosedLoop::Sense() {
  if (!status_.ok()) return status_;
  Enter(Part::kSense);
  s_.index = samples_;
  s_.t = static_cast<double>(samples_) * dt_;
  if (Status stop = monitor_.CheckInterruption(s_.t); !stop.ok()) return Stop(std::move(stop));
  s_.chi = plant_.state();
  s_.r = load_.point(s_.t);
  if (Status stop = monitor_.CheckTruth(s_); !stop.ok()) return Stop(std::move(stop));
  if (s_.index > 0) s_.y = sensors_.Measure(s_.chi, s_.r);
  return status_;
}

const Status& ClosedLoop::Estimate() {
  if (!status_.ok()) return status_;
  Enter(Part::kEstimate);
  if (s_.index > 0) {  // with the u held over the last sample
    Status predicted = SampleMonitor::CheckFilter(estimator_->Predict(s_.u, dt_), s_.t);
    if (!predicted.ok()) return Stop(std::move(predicted));
  }
  EstimatorUpdate update = estimator_->Update(s_.y);
  RecordFilterUpdate(*estimator_, update, config_.estimator, &s_);
  s_.nees = update.motion_factor ? MotionNeesFromFactor(s_.x_hat, s_.chi, *update.motion_factor)
                                 : MotionNees(s_.x_hat, s_.chi, s_.P);
  if (Status stop = SampleMonitor::CheckFilter(std::move(update.status), s_.t); !stop.ok()) {
    return Stop(std::move(stop));
  }
  if (Status stop = monitor_.CheckEstimate(s_); !stop.ok()) return Stop(std::move(stop));
  return status_;
}

const Status& ClosedLoop::Control() {
  if (!status_.ok()) return status_;
  Enter(Part::kControl);
  const ReferencePoint ref = reference_.At(s_.t);
  s_.q_ref = ref.q;
  if (law_) {
    s_.u = law_(s_.t, s_.x_hat, reference_.holds() ? controller_.chi_ref() : ref.Chi());
    s_.u_ff.setZero();
  } else {
    try {
      if (reference_.holds()) {
        s_.u = controller_.Compute(s_.x_hat, controller_.chi_ref(), &s_.u_ff, s_.bias);
      } else {
        s_.u = controller_.Compute(s_.x_hat, ref.Chi(), &s_.u_ff, s_.bias);
        if (config_.controller.reference_feedforward) {
          s_.u += CalcReferenceFeedforward(controller_.model(), controller_.u0(), ref.q, ref.twist,
                                           ref.acceleration);
        }
      }
    } catch (const std::runtime_error& e) {  // B(q̂) singular: the estimate is degenerate
      return Stop({StopReason::kPose, s_.t, e.what()});
    }
  }
  if (Status stop = SampleMonitor::CheckControl(s_); !stop.ok()) return Stop(std::move(stop));
  const double u_limit = config_.actuator.force_limit;
  const Vector6d u_command = s_.u;  // before the clipping: what the anti-windup judges
  s_.saturated = (s_.u.cwiseAbs().array() > u_limit).any();
  if (s_.saturated) {
    s_.u = s_.u.cwiseMax(-u_limit).cwiseMin(u_limit);
    ++saturated_samples_;
  }
  controller_.AdvanceIntegrator(s_.q_ref, s_.x_hat.head<6>(), u_command, u_limit, dt_);
  s_.f = load_.force(s_.t);  // the paper's step: the vector exactly when k_on <= k < k_off
  ++samples_;
  status_.time = s_.t;
  return status_;
}

ClosedLoopResult RunClosedLoop(const ScenarioConfig& config, SampleSink* sink,
                               const std::atomic<bool>* cancel) {
  ClosedLoop loop(config, cancel);
  while (!loop.done()) {
    if (loop.Step().ok() && sink != nullptr) sink->OnSample(loop.sample());
  }
  ClosedLoopResult result;
  result.status = loop.status();
  result.samples = loop.samples();
  result.saturated_samples = loop.saturated_samples();
  result.counters = loop.counters();
  return result;
}

}  // namespace stewart
