// `stewart-run analyze`: the linearisation at the operating point of a run —
// controllability rank and indices, the gains K (and K_integral with integral
// action), the closed loop's state matrix and eigenvalues and the
// observability table of the paper's Table 1 — all of the run's
// design model (design.*, by default the platform).
#pragma once

#include <string>

#include "stewart/control/linear_analysis.h"
#include "stewart/sim/scenario.h"

namespace stewart {

/// Linearises the run's design model at home with u = u₀ and analyses it;
/// the observability cases use the run's force vector (or the paper's when
/// the run's is zero) at the force point at t = 0.
AnalysisReport AnalyzeScenario(const ScenarioConfig& config);

/// Readable tables of the report (plain text with Markdown tables). The
/// file of `stewart-run analyze -o` is io/analysis_writer.h's.
std::string FormatAnalysis(const AnalysisReport& report);

}  // namespace stewart
