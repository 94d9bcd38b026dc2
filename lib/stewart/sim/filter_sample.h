// What a filter update puts into a sample: shared by the closed loop
// (sim/closed_loop.h) and the filter replay (sim/replay.h), so that both
// record the same fields the same way.
#pragma once

#include "stewart/estimation/estimator.h"
#include "stewart/estimation/platform_filter.h"
#include "stewart/sim/sample.h"

namespace stewart {

/// Sets s->x_hat, P, nis, nis_dof, leg_innovation, mode_probability, bias
/// and bias_estimated from `estimator` after `update`, its last update.
inline void RecordFilterUpdate(const Estimator& estimator, const EstimatorUpdate& update,
                               const EstimatorOptions& options, Sample* s) {
  s->x_hat = estimator.estimate();
  s->P = estimator.covariance();
  s->nis = update.nis;
  s->nis_dof = update.nis_dof;
  s->leg_innovation = update.leg_innovation;
  s->mode_probability = estimator.diagnostics().mode_probability;
  s->bias = estimator.bias_force();
  s->bias_estimated = options.bias.process_std > 0;
}

}  // namespace stewart
