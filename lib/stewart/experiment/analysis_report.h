// `stewart-run analyze`: the linearisation at the operating point of a run —
// controllability rank and indices, the gains K (and K_integral with integral
// action), the closed loop's state matrix and eigenvalues and the
// observability table of the paper's Table 1 — all of the run's
// design model (design.*, by default the platform).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stewart/control/analysis.h"
#include "stewart/control/integral_action.h"
#include "stewart/control/lqr.h"
#include "stewart/control/pole_placement.h"
#include "stewart/model/augmented_model.h"
#include "stewart/sim/scenario.h"

namespace stewart {

class TraceFile;

struct AnalysisReport {
  bool design_differs = false;  // the run's design model is not its platform
  PlantJacobians linear_model;  // A (12×12), D (12×6) of the design model at (χ₀, u₀)
  ControllabilityReport controllability;
  PolePlacement design;                          // the pole placement (always computed)
  std::optional<LqrDesign> lqr;                  // controller.kind: lqr, no integral action
  std::optional<IntegralDesign> integral;        // controller.integral (its LQI with kind lqr)
  Mat<double, 6, 12> K;                          // the controller's gain on δχ
  /// The closed loop's state matrix: A + DK (12×12), or with integral action
  /// A + D [K, K_integral] of the plant augmented with ξ (18×18).
  Eigen::MatrixXd closed_loop_A;
  Eigen::VectorXcd closed_loop_eigenvalues;      // eig(closed_loop_A), 1/s (12 or 18)
  std::vector<ObservabilityCase> observability;  // Table 1's six cases
  /// The spec's sensors.point_axes, f = 0 and f ≠ 0 (the same f and r).
  std::vector<ObservabilityCase> spec_axes;
};

/// Linearises the run's design model at home with u = u₀ and analyses it;
/// the observability cases use the run's force vector (or the paper's when
/// the run's is zero) at the force point at t = 0.
AnalysisReport AnalyzeScenario(const ScenarioConfig& config);

/// Readable tables of the report (plain text with Markdown tables).
std::string FormatAnalysis(const AnalysisReport& report);

/// Dataset names of the Table 1 cases under analysis/unobservable_directions/
/// ("observed_f0", "observed_f", "unobserved_f0", …).
std::string CaseName(const ObservabilityCase& c);

/// Writes the linear model under `group` (e.g. "/run/analysis/"): A, D, K,
/// P (LQR and LQI only; 18×18 for the LQI), with integral action K_integral
/// (6×6), closed_loop_A (12×12, or 18×18 with integral action) and
/// unobservable_directions/<case> (18×k, columns of an orthonormal basis in
/// filter-state order), each with `units` and `columns`.
void StoreLinearModel(TraceFile& file, const std::string& group, const AnalysisReport& report);

}  // namespace stewart
