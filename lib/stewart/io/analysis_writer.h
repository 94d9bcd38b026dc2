// The file of `stewart-run analyze -o` (a contract: scripts read these
// names). A TraceFile with the root attributes `version` and `spec_name`
// and, for each run, the group /<run>/analysis/ with
//   controllability_rank (int64), controllability_indices (1×6 int64),
//   closed_loop_eigenvalues (n×2: real, imaginary; 1/s),
//   observability_rank_added (3×6 int64: rows H, HA, HA², one column per
//   Table 1 case), table1 (the Markdown table, a string),
//   A, D, K, P (LQR and LQI only; 18×18 for the LQI), K_integral (6×6, with
//   integral action), closed_loop_A (12×12, or 18×18 with integral action),
//   observability_ranks/<case> (1×4 int64, the spec's point axes) and
//   unobservable_directions/<case> (18×k, orthonormal columns in
//   filter-state order),
// each dataset with `units` and, a matrix, `columns`.
#pragma once

#include <string>
#include <vector>

#include "stewart/control/analysis.h"
#include "stewart/control/linear_analysis.h"
#include "stewart/io/trace_file.h"

namespace stewart {

/// Dataset names of the Table 1 cases under analysis/unobservable_directions/
/// and analysis/observability_ranks/ ("observed_f0", "observed_f",
/// "unobserved_f0", …, "spec_axes_f").
std::string CaseName(const ObservabilityCase& c);

/// Writes the analysis datasets of one run under `group` (e.g.
/// "/run/analysis/"), as listed above. Throws OutputError.
void WriteAnalysis(TraceFile& file, const std::string& group, const AnalysisReport& report);

/// Writes the whole file at `path` (replacing an existing one only with
/// `overwrite`): the root attributes, then reports[i] under
/// /<runs[i]>/analysis/, then commits it. Throws OutputError.
void WriteAnalysisFile(const std::string& path, bool overwrite, const std::string& spec_name,
                       const std::string& version, const std::vector<std::string>& runs,
                       const std::vector<AnalysisReport>& reports);

}  // namespace stewart
