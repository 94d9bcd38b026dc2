// The metrics of a run (doc/model.md "Metrics"; names as in the HDF5 `metrics`
// group), accumulated sample by sample so that memory stays flat.
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "stewart/sim/closed_loop.h"

namespace stewart {

/// s after each onset or release of the true force left out of mean_nis and
/// nis_above_999: the paper's EKF needs about 0.6 s after the paper's step
/// before its NIS is back under χ²'s 99.9 % quantile.
inline constexpr double kNisTransient = 1.0;

struct Metrics {
  double peak_z = 0;              // m, max |z − z₀|
  double peak_theta_y = 0;        // rad, the θy of largest magnitude, signed
  double peak_angle = 0;          // rad, max over samples and axes of |θ − θ₀|
  double rms_position_error = 0;  // m, RMS of |t − t₀|
  double rms_angle_error = 0;     // rad, RMS of |θ − θ₀|
  double force_settle_time = std::numeric_limits<double>::quiet_NaN();  // s after onset; NaN: never
  double rms_force_error = 0;             // N, RMS of |f̂ − f| while the force is on
  double rms_angular_velocity_error = 0;  // rad/s, RMS of |ω̂ − ω|
  double mean_nees = std::numeric_limits<double>::quiet_NaN();           // before the first onset
  double steady_angle_error = std::numeric_limits<double>::quiet_NaN();  // rad, t ≥ steady_from
  double saturated_samples = 0;            // samples whose u hit actuator.force_limit
  double rms_tracking_position_error = 0;  // m, RMS of |t − t_ref| (the reference's q_ref)
  double rms_tracking_angle_error = 0;     // rad, RMS of |θ − θ_ref|
  /// s, the largest over the onsets and releases of the delay from the event
  /// to the first later sample where the right hypothesis holds: mode
  /// probability > 0.5 (mh-ekf); for ekf |f̂| above (onset) or below
  /// (release) half the force's magnitude. +inf if an event is never
  /// detected before the next one or the end; NaN without events.
  double detection_delay = std::numeric_limits<double>::quiet_NaN();
  /// Entries of the force hypothesis (probability rising above 0.5) at a
  /// sample where no force acted since the previous one (mh-ekf; NaN for ekf).
  double false_alarms = std::numeric_limits<double>::quiet_NaN();
  /// N, RMS of |f̂ − f| over the samples from 0.5 s after each onset or
  /// release to the next one; NaN if there are none.
  double steady_force_error = std::numeric_limits<double>::quiet_NaN();
  /// m, max |z − z₀| over [on, off) and over [off, end] of the first push
  /// (the first sample with f ≠ 0, the first after it with f = 0); NaN
  /// without a push (or, for the release, without its end).
  double peak_z_onset = std::numeric_limits<double>::quiet_NaN();
  double peak_z_release = std::numeric_limits<double>::quiet_NaN();
  /// m, RMS of |t − t₀| over t ≥ steady_from (beside steady_angle_error).
  double steady_position_error = std::numeric_limits<double>::quiet_NaN();
  /// How often the most probable hypothesis changes from one sample to the
  /// next (mh-ekf); 0 for a single filter.
  double mode_switches = 0;
  /// Mean NIS, and the fraction of samples whose NIS exceeds the 99.9 %
  /// quantile of χ² for the rows measured (0.001 for a consistent filter),
  /// over the samples with an update outside the kNisTransient seconds after
  /// each onset or release of the true force (where the random-walk force
  /// model is known to be violated); NaN without such samples.
  double mean_nis = std::numeric_limits<double>::quiet_NaN();
  double nis_above_999 = std::numeric_limits<double>::quiet_NaN();

  /// (name, value) in the order of the HDF5 layout.
  std::vector<std::pair<std::string, double>> Named() const;
};

/// Accumulates Metrics from the samples of one run.
class MetricsAccumulator : public SampleSink {
 public:
  /// `home`: the home pose q₀; `steady_from` (s): start of the window of
  /// steady_angle_error; `settle_hold` (s): how long |f̂ − f| < 0.1|f| must
  /// hold for the force to count as settled (0.2 s in doc/model.md).
  MetricsAccumulator(const Vector6d& home, double steady_from, double settle_hold = 0.2);

  void OnSample(const Sample& s) override;
  /// The metrics of the samples seen so far.
  Metrics Result() const;

 private:
  Vector6d home_;
  double steady_from_, settle_hold_;
  Metrics m_;
  long n_ = 0, n_force_ = 0, n_nees_ = 0, n_steady_ = 0;
  double sum_track_pos2_ = 0, sum_track_ang2_ = 0;
  double sum_pos2_ = 0, sum_ang2_ = 0, sum_force2_ = 0, sum_w2_ = 0, sum_nees_ = 0,
         sum_steady2_ = 0;
  bool force_seen_ = false;
  double onset_time_ = 0;
  double candidate_ = -1;  // start of the current run of settled samples; < 0: none
  bool settled_ = false;
  void OnEvents(const Sample& s, bool force_on);
  // Events (onsets and releases) for detection_delay and steady_force_error.
  bool previous_on_ = false;
  bool has_event_ = false, pending_ = false, event_is_onset_ = false;
  long event_index_ = 0;
  double event_time_ = 0, event_force_ = 0;  // s, N (|f| of the onset / before the release)
  double previous_force_prob_ = std::numeric_limits<double>::quiet_NaN();
  long n_steady_force_ = 0;
  double sum_steady_force2_ = 0;
  // The first push (peak_z_onset, peak_z_release): 0 before it, 1 while
  // on, 2 after its release.
  int push_phase_ = 0;
  double sum_steady_pos2_ = 0;
  int previous_mode_ = -1;  // most probable hypothesis of the previous sample; -1: none
  long n_nis_ = 0, n_nis_above_ = 0;
  double sum_nis_ = 0;
  double last_event_time_ = -std::numeric_limits<double>::infinity();
  void OnConsistency(const Sample& s, bool force_on, double z_error);
};

/// Metrics of a whole run of `config`: runs it (no trace kept).
Metrics ComputeMetrics(const ScenarioConfig& config, ClosedLoopResult* result = nullptr);

}  // namespace stewart
