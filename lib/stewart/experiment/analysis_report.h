// `stewart-run analyze`: the linearisation at the operating point of a run —
// controllability rank and indices, the gain K, the closed-loop eigenvalues
// and the observability table of the paper's Table 1.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "stewart/control/analysis.h"
#include "stewart/control/pole_placement.h"
#include "stewart/sim/scenario.h"

namespace stewart {

struct AnalysisReport {
  ControllabilityReport controllability;
  PolePlacement design;
  Eigen::VectorXcd closed_loop_eigenvalues;      // eig(A + DK), 1/s
  std::vector<ObservabilityCase> observability;  // Table 1's six cases
};

/// Linearises the run's platform at home with u = u₀ and analyses it; the
/// observability cases use the run's force vector (or the paper's when the
/// run's is zero) at the force point at t = 0.
AnalysisReport AnalyzeScenario(const ScenarioConfig& config);

/// Readable tables of the report (plain text with Markdown tables).
std::string FormatAnalysis(const AnalysisReport& report);

}  // namespace stewart
