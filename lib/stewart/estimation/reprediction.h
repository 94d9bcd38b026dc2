// The re-prediction a compensated measurement delay needs, for a filter on
// any model of ExtendedKalmanFilter's form (kalman_filter.h): the inputs
// held since the sample whose measurement was fused last, and a snapshot of
// the filter's estimate (x, P) predicted open-loop through them. The filter
// is never changed: every sample its fresh estimate is copied and
// re-predicted (estimation/latency_compensation.h does so for any
// Estimator).
#pragma once

#include <algorithm>
#include <cstddef>
#include <deque>
#include <utility>

#include <Eigen/Core>

namespace stewart {

template <class Model>
class Reprediction {
 public:
  static constexpr int kStates = Model::kStates;
  using Input = typename Model::Input;
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using StateMatrix = Eigen::Matrix<double, kStates, kStates>;

  /// `model`: the model the snapshot is predicted with; `process_noise`: the
  /// per-step Q whose diagonal each pending sample adds; `max_chunk_samples`
  /// (≥ 1): the samples propagated with one state-transition matrix.
  Reprediction(Model model, const StateMatrix& process_noise, int max_chunk_samples)
      : model_(std::move(model)),
        q_(process_noise.diagonal()),
        chunk_(static_cast<std::size_t>(std::max(1, max_chunk_samples))) {}

  /// Appends the input `u` held over `dt` (s), not yet fused.
  void Push(const Input& u, double dt) { pending_.emplace_back(u, dt); }
  /// Removes and returns the oldest pending (input, Δt); there must be one.
  std::pair<Input, double> PopOldest() {
    const std::pair<Input, double> oldest = pending_.front();
    pending_.pop_front();
    return oldest;
  }
  bool empty() const { return pending_.empty(); }
  /// The model, to configure what does not change its equations (a known
  /// force over the span).
  Model& model() { return model_; }

  /// The snapshot (*x, *P) predicted through the pending inputs, oldest
  /// first: x by Model::Predict input by input; P chunk by chunk of at most
  /// max_chunk_samples, P ← Φ P Φᵀ + n diag(q) symmetrised, Φ that of the
  /// chunk's whole span at its start with its time-weighted mean input, n
  /// its samples. States with zero variance in the snapshot (held exactly
  /// by the filter) take no process noise.
  void Apply(StateVector* x, StateMatrix* P) const {
    StateVector q = q_;
    for (int i = 0; i < kStates; ++i) {
      if ((*P)(i, i) == 0) q(i) = 0;
    }
    std::size_t next = 0;
    while (next < pending_.size()) {
      const std::size_t end = std::min(pending_.size(), next + chunk_);
      double span = 0;
      Input u_mean = Input::Zero();
      for (std::size_t i = next; i < end; ++i) {
        span += pending_[i].second;
        u_mean += pending_[i].first * pending_[i].second;
      }
      u_mean /= span;
      StateMatrix Phi;
      model_.Predict(*x, u_mean, span, &Phi);
      for (std::size_t i = next; i < end; ++i) {
        *x = model_.Predict(*x, pending_[i].first, pending_[i].second, nullptr);
      }
      StateMatrix propagated = Phi * *P * Phi.transpose();
      propagated.diagonal() += static_cast<double>(end - next) * q;
      *P = 0.5 * (propagated + propagated.transpose());
      next = end;
    }
  }

 private:
  Model model_;
  StateVector q_;
  std::size_t chunk_;
  std::deque<std::pair<Input, double>> pending_;  // (u, Δt) not yet fused, oldest first
};

}  // namespace stewart
