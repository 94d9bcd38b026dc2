// The linear analysis of a run's design model at its operating point, as
// `stewart-run analyze` reports it: the linear model, controllability, the
// controller's design and gains, the closed loop and the observability
// table of the paper's Table 1. Plain data: experiment/analysis_report.h
// computes it from a spec's run, io/analysis_writer.h stores it.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "stewart/control/analysis.h"
#include "stewart/control/integral_action.h"
#include "stewart/control/lqr.h"
#include "stewart/control/pole_placement.h"
#include "stewart/model/augmented_model.h"

namespace stewart {

struct AnalysisReport {
  bool design_differs = false;  // the run's design model is not its platform
  PlantJacobians linear_model;  // A (12×12), D (12×6) of the design model at (χ₀, u₀)
  ControllabilityReport controllability;
  PolePlacement design;                    // the pole placement (always computed)
  std::optional<LqrDesign> lqr;            // controller.kind: lqr, no integral action
  std::optional<IntegralDesign> integral;  // controller.integral (its LQI with kind lqr)
  Mat<double, 6, 12> K;                    // the controller's gain on δχ
  /// The closed loop's state matrix: A + DK (12×12), or with integral action
  /// A + D [K, K_integral] of the plant augmented with ξ (18×18).
  Eigen::MatrixXd closed_loop_A;
  Eigen::VectorXcd closed_loop_eigenvalues;      // eig(closed_loop_A), 1/s (12 or 18)
  std::vector<ObservabilityCase> observability;  // Table 1's six cases
  /// The spec's sensors.point_axes, f = 0 and f ≠ 0 (the same f and r).
  std::vector<ObservabilityCase> spec_axes;

  /// The LQI design of a report with integral action and kind lqr, else null.
  const LqrDesignOf<18>* lqi() const {
    return integral && integral->lqi ? &*integral->lqi : nullptr;
  }
};

}  // namespace stewart
