#include "stewart/experiment/analysis_report.h"

#include <cstdio>
#include <sstream>

#include "stewart/control/controller.h"
#include "stewart/control/linearization.h"

namespace stewart {

AnalysisReport AnalyzeScenario(const ScenarioConfig& config) {
  config.Validate();
  const PlatformModel model(config.platform);
  const PlantJacobians J = LinearizeAtOperatingPoint(model);
  AnalysisReport report;
  report.controllability = AnalyzeControllability(J.A, J.D);
  report.design = PlacePoles(J.A, J.D, config.controller.poles);
  report.closed_loop_eigenvalues = report.design.closed_loop_eigenvalues;
  const Vector3d f = config.force.vector.isZero(0.0) ? Vector3d(1, -0.5, 7) : config.force.vector;
  report.observability = ReproduceTable1(model, f, config.force.point.At(0.0));
  return report;
}

std::string FormatAnalysis(const AnalysisReport& r) {
  std::ostringstream os;
  char buf[128];
  os << "Controllability at home (u = u0): rank " << r.controllability.rank << " of 12, indices";
  for (int mu : r.controllability.indices) os << " " << mu;
  os << "\n\nGain K (6x12; columns t, theta, tdot, omega):\n";
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 12; ++j) {
      std::snprintf(buf, sizeof buf, "%11.4f", r.design.K(i, j));
      os << buf;
    }
    os << "\n";
  }
  os << "\nClosed-loop eigenvalues of A + DK (1/s):";
  for (Eigen::Index k = 0; k < r.closed_loop_eigenvalues.size(); ++k) {
    const auto& e = r.closed_loop_eigenvalues(k);
    std::snprintf(buf, sizeof buf, " %.6g%+.2gi", e.real(), e.imag());
    os << buf;
  }
  os << "\n\nObservability (rank added by each block row; paper's Table 1):\n\n"
     << FormatTable1(r.observability);
  return os.str();
}

}  // namespace stewart
