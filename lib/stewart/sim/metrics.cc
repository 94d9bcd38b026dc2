#include "stewart/sim/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stewart/estimation/chi_square.h"

namespace stewart {

std::vector<std::pair<std::string, double>> Metrics::Named() const {
  return {{"peak_z", peak_z},
          {"peak_theta_y", peak_theta_y},
          {"peak_angle", peak_angle},
          {"rms_position_error", rms_position_error},
          {"rms_angle_error", rms_angle_error},
          {"force_settle_time", force_settle_time},
          {"rms_force_error", rms_force_error},
          {"rms_angular_velocity_error", rms_angular_velocity_error},
          {"mean_nees", mean_nees},
          {"steady_angle_error", steady_angle_error},
          {"saturated_samples", saturated_samples},
          {"rms_tracking_position_error", rms_tracking_position_error},
          {"rms_tracking_angle_error", rms_tracking_angle_error},
          {"detection_delay", detection_delay},
          {"false_alarms", false_alarms},
          {"steady_force_error", steady_force_error},
          {"peak_z_onset", peak_z_onset},
          {"peak_z_release", peak_z_release},
          {"steady_position_error", steady_position_error},
          {"mode_switches", mode_switches},
          {"mean_nis", mean_nis},
          {"nis_above_999", nis_above_999}};
}

MetricsAccumulator::MetricsAccumulator(const Vector6d& home, double steady_from, double settle_hold)
    : home_(home), steady_from_(steady_from), settle_hold_(settle_hold) {}

void MetricsAccumulator::OnSample(const Sample& s) {
  using namespace state;
  // The true pose's offsets from home: position (m, W) and X-Y-Z angles (rad).
  const Vector3d position_error = s.chi.segment<3>(kPosition) - home_.head<3>();
  const Vector3d angle_error = s.chi.segment<3>(kAngle) - home_.tail<3>();
  ++n_;
  if (s.saturated) m_.saturated_samples += 1;
  m_.peak_z = std::max(m_.peak_z, std::abs(position_error.z()));
  if (std::abs(angle_error.y()) > std::abs(m_.peak_theta_y)) m_.peak_theta_y = angle_error.y();
  m_.peak_angle = std::max(m_.peak_angle, angle_error.cwiseAbs().maxCoeff());
  sum_pos2_ += position_error.squaredNorm();
  sum_ang2_ += angle_error.squaredNorm();
  sum_track_pos2_ += (s.chi.segment<3>(kPosition) - s.q_ref.head<3>()).squaredNorm();
  sum_track_ang2_ += (s.chi.segment<3>(kAngle) - s.q_ref.tail<3>()).squaredNorm();
  sum_w2_ +=
      (s.x_hat.segment<3>(kAngularVelocity) - s.chi.segment<3>(kAngularVelocity)).squaredNorm();
  if (s.t >= steady_from_ - 1e-9) {
    ++n_steady_;
    sum_steady2_ += angle_error.squaredNorm();
    sum_steady_pos2_ += position_error.squaredNorm();
  }

  const bool force_on = s.f.squaredNorm() > 0;
  OnConsistency(s, force_on, std::abs(position_error.z()));
  if (force_on && !force_seen_) {
    force_seen_ = true;
    onset_time_ = s.t;
  }
  if (!force_seen_) {
    // NEES of the 12 motion states, before the first onset (doc/model.md).
    if (!std::isnan(s.nees)) {
      sum_nees_ += s.nees;
      ++n_nees_;
    }
  }
  if (force_on) {
    const double err = (s.x_hat.segment<3>(kForce) - s.f).norm();
    ++n_force_;
    sum_force2_ += err * err;
  }
  OnEvents(s, force_on);
  // Settling: the first sample from which |f̂ − f| < 0.1 |f| holds for the next
  // settle_hold seconds, measured against the force at its first onset.
  if (force_seen_ && !settled_) {
    const double err = (s.x_hat.segment<3>(kForce) - s.f).norm();
    const bool within = force_on && err < 0.1 * s.f.norm();
    if (!within) {
      candidate_ = -1;
    } else {
      if (candidate_ < 0) candidate_ = s.t;
      if (s.t - candidate_ >= settle_hold_ - 1e-9) {
        settled_ = true;
        m_.force_settle_time = candidate_ - onset_time_;
      }
    }
  }
}

void MetricsAccumulator::OnConsistency(const Sample& s, bool force_on, double z_error) {
  // The first push's phases; previous_on_ is the force of the sample before.
  if (push_phase_ == 0 && force_on) {
    push_phase_ = 1;
    m_.peak_z_onset = 0;
  } else if (push_phase_ == 1 && !force_on) {
    push_phase_ = 2;
    m_.peak_z_release = 0;
  }
  if (push_phase_ == 1) m_.peak_z_onset = std::max(m_.peak_z_onset, z_error);
  if (push_phase_ == 2) m_.peak_z_release = std::max(m_.peak_z_release, z_error);

  if (std::isfinite(s.mode_probability(1))) {
    const int mode = s.mode_probability(1) > s.mode_probability(0) ? 1 : 0;
    if (previous_mode_ >= 0 && mode != previous_mode_) m_.mode_switches += 1;
    previous_mode_ = mode;
  }

  if (force_on != previous_on_) last_event_time_ = s.t;  // an onset or a release at t_k
  const bool transient = s.t < last_event_time_ + kNisTransient - 1e-9;
  if (!transient && std::isfinite(s.nis)) {
    ++n_nis_;
    sum_nis_ += s.nis;
    if (s.nis > ChiSquareQuantile999(s.nis_dof)) ++n_nis_above_;
  }
}

void MetricsAccumulator::OnEvents(const Sample& s, bool force_on) {
  const double inf = std::numeric_limits<double>::infinity();
  const double f_hat = s.x_hat.segment<3>(state::kForce).norm();
  const bool has_modes = std::isfinite(s.mode_probability(1));
  if (s.index == 0 && has_modes) m_.false_alarms = 0;
  if (force_on != previous_on_) {            // an onset or a release at t_k
    if (pending_) m_.detection_delay = inf;  // the previous one was never detected
    event_force_ = force_on ? s.f.norm() : event_force_;
    has_event_ = pending_ = true;
    event_is_onset_ = force_on;
    event_time_ = s.t;
    event_index_ = s.index;
    if (std::isnan(m_.detection_delay)) m_.detection_delay = 0;
  }
  // Which hypothesis the estimator holds: the force one when its
  // probability exceeds 0.5; for ekf when |f̂| exceeds half the force of
  // the latest onset (undefined before any onset).
  bool in_force = false;
  bool defined = true;
  if (has_modes) {
    in_force = s.mode_probability(1) > 0.5;
  } else if (event_force_ > 0) {
    in_force = f_hat > 0.5 * event_force_;
  } else {
    defined = false;
  }
  if (pending_ && defined && s.index > event_index_ && in_force == event_is_onset_) {
    m_.detection_delay = std::max(m_.detection_delay, s.t - event_time_);
    pending_ = false;
  }
  if (has_modes && !force_on && !previous_on_ && s.index > 0 && in_force &&
      !(previous_force_prob_ > 0.5)) {
    m_.false_alarms += 1;
  }
  if (has_event_ && s.t >= event_time_ + 0.5 - 1e-9) {
    ++n_steady_force_;
    sum_steady_force2_ += (s.x_hat.segment<3>(state::kForce) - s.f).squaredNorm();
  }
  previous_force_prob_ = s.mode_probability(1);
  previous_on_ = force_on;
}

Metrics MetricsAccumulator::Result() const {
  Metrics m = m_;
  auto rms = [](double sum, long n) { return n > 0 ? std::sqrt(sum / n) : 0.0; };
  m.rms_position_error = rms(sum_pos2_, n_);
  m.rms_angle_error = rms(sum_ang2_, n_);
  m.rms_angular_velocity_error = rms(sum_w2_, n_);
  m.rms_tracking_position_error = rms(sum_track_pos2_, n_);
  m.rms_tracking_angle_error = rms(sum_track_ang2_, n_);
  m.rms_force_error = rms(sum_force2_, n_force_);
  if (n_nees_ > 0) m.mean_nees = sum_nees_ / n_nees_;
  if (n_steady_ > 0) m.steady_angle_error = rms(sum_steady2_, n_steady_);
  if (n_steady_ > 0) m.steady_position_error = rms(sum_steady_pos2_, n_steady_);
  if (n_nis_ > 0) {
    m.mean_nis = sum_nis_ / n_nis_;
    m.nis_above_999 = static_cast<double>(n_nis_above_) / n_nis_;
  }
  if (n_steady_force_ > 0) m.steady_force_error = rms(sum_steady_force2_, n_steady_force_);
  if (pending_) m.detection_delay = std::numeric_limits<double>::infinity();
  return m;
}

Metrics ComputeMetrics(const ScenarioConfig& config, ClosedLoopResult* result) {
  config.Validate();
  const PlatformModel model(config.platform);
  MetricsAccumulator acc(model.home(), config.steady_from);
  const ClosedLoopResult r = RunClosedLoop(config, &acc);
  if (result != nullptr) *result = r;
  return acc.Result();
}

}  // namespace stewart
