#include "stewart/experiment/analysis_report.h"

#include <cstdio>
#include <sstream>

#include "stewart/control/controller.h"
#include "stewart/io/analysis_writer.h"
#include "stewart/model/linearization.h"

namespace stewart {
namespace {

const char* const kStateNames[18] = {"x",  "y",  "z",  "θx", "θy", "θz", "ẋ",  "ẏ",  "ż",
                                     "ωx", "ωy", "ωz", "fx", "fy", "fz", "rx", "ry", "rz"};

void FormatMatrix(std::ostringstream& os, const Eigen::MatrixXd& m) {
  char buf[32];
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      std::snprintf(buf, sizeof buf, "%11.4f", m(i, j));
      os << buf;
    }
    os << "\n";
  }
}

}  // namespace

AnalysisReport AnalyzeScenario(const ScenarioConfig& config) {
  config.Validate();
  const PlatformModel model(config.DesignPlatform());
  const LinearController controller(model, config.controller);
  AnalysisReport report;
  report.design_differs = config.design.has_value();
  report.linear_model = LinearizeAtOperatingPoint(model);
  report.controllability = AnalyzeControllability(report.linear_model.A, report.linear_model.D);
  report.design = controller.design();
  report.lqr = controller.lqr();
  report.integral = controller.integral();
  report.K = controller.K();
  if (report.integral) {
    report.closed_loop_A = report.integral->closed_loop_A;
    report.closed_loop_eigenvalues = report.integral->closed_loop_eigenvalues;
  } else {
    report.closed_loop_A = report.linear_model.A + report.linear_model.D * report.K;
    report.closed_loop_eigenvalues =
        report.lqr ? report.lqr->closed_loop_eigenvalues : report.design.closed_loop_eigenvalues;
  }
  const Vector3d f = config.force.vector.isZero(0.0) ? Vector3d(1, -0.5, 7) : config.force.vector;
  report.observability = ReproduceTable1(model, f, config.force.point.At(0.0));
  for (const Vector3d& force : {Vector3d(Vector3d::Zero()), f}) {
    report.spec_axes.push_back(
        AnalyzeObservability(model, config.sensors.point_axes, force, config.force.point.At(0.0)));
  }
  return report;
}

std::string FormatAnalysis(const AnalysisReport& r) {
  std::ostringstream os;
  char buf[128];
  os << "Model: " << (r.design_differs ? "the design model (design.*)" : "the platform")
     << ", the one the controller and the filter are built on\n\n";
  os << "Controllability at home (u = u0): rank " << r.controllability.rank << " of 12, indices";
  for (int mu : r.controllability.indices) os << " " << mu;
  const LqrDesignOf<18>* lqi = r.lqi();
  const bool lqr = r.lqr || lqi != nullptr;
  os << "\n\nGain K (6x12; columns t, theta, tdot, omega; "
     << (lqi   ? "LQI"
         : lqr ? "LQR"
               : "pole placement")
     << "):\n";
  FormatMatrix(os, r.K);
  if (r.integral) {
    os << "\nIntegral action: xi' = q_ref - q_hat; gain K_integral (6x6; columns xi of x, y, z, "
          "theta x, y, z):\n";
    FormatMatrix(os, r.integral->K_integral);
  }
  if (lqr) {
    const double residual = lqi ? lqi->residual : r.lqr->residual;
    const int iterations = lqi ? lqi->iterations : r.lqr->iterations;
    std::snprintf(buf, sizeof buf, "%.3g", residual);
    os << "\n"
       << (lqi ? "LQI" : "LQR") << ": P solves A'P + PA - PDR^-1D'P + Q = 0, residual " << buf
       << " (Frobenius), " << iterations << " Newton-Kleinman iterations\n";
  }
  os << "\nClosed-loop eigenvalues of "
     << (r.integral ? "the 18-state loop with the integrator states, A + D [K, K_integral]"
                    : "the 12-state loop A + DK")
     << " (1/s, " << r.closed_loop_eigenvalues.size() << "):";
  for (Eigen::Index k = 0; k < r.closed_loop_eigenvalues.size(); ++k) {
    const auto& e = r.closed_loop_eigenvalues(k);
    std::snprintf(buf, sizeof buf, " %.6g%+.2gi", e.real(), e.imag());
    os << buf;
  }
  os << "\n\nObservability (rank added by each block row; paper's Table 1):\n\n"
     << FormatTable1(r.observability);
  os << "\nObservability with the spec's sensors.point_axes:\n\n" << FormatTable1(r.spec_axes);
  os << "\nUnobservable directions (orthonormal basis of the null space of [H; HA; HA²],\n"
        "filter state x, y, z, θx, θy, θz, ẋ, ẏ, ż, ωx, ωy, ωz, fx, fy, fz, rx, ry, rz;\n"
        "entries below 1e-9 omitted):\n";
  std::vector<ObservabilityCase> cases = r.observability;
  cases.insert(cases.end(), r.spec_axes.begin(), r.spec_axes.end());
  for (const ObservabilityCase& c : cases) {
    const Eigen::MatrixXd& N = c.unobservable_directions;
    os << "  " << CaseName(c) << ":" << (N.cols() == 0 ? " none" : "") << "\n";
    for (Eigen::Index j = 0; j < N.cols(); ++j) {
      os << "    [";
      bool first = true;
      for (int i = 0; i < 18; ++i) {
        if (std::abs(N(i, j)) < 1e-9) continue;
        std::snprintf(buf, sizeof buf, "%s%+.4f %s", first ? "" : ", ", N(i, j), kStateNames[i]);
        os << buf;
        first = false;
      }
      os << "]\n";
    }
  }
  return os.str();
}

}  // namespace stewart
