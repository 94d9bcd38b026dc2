#include "stewart/io/analysis_writer.h"

#include <cstdint>

#include <Eigen/Core>

namespace stewart {
namespace {

// A, D, K, P, K_integral, closed_loop_A, observability_ranks/ and
// unobservable_directions/ of `r` under `group`.
void WriteLinearModel(TraceFile& file, const std::string& group, const AnalysisReport& r) {
  // Columns of A, K and P are the 12 plant states; those of D are the legs.
  const char* kStateColumns = "x, y, z, θx, θy, θz, ẋ, ẏ, ż, ωx, ωy, ωz";
  file.WriteMatrix(group + "A", r.linear_model.A,
                   "SI: entry (i, j) in (unit of d chi_i/dt)/(unit of chi_j); chi = t (m), theta "
                   "(rad), tdot (m/s), omega (rad/s)",
                   kStateColumns);
  file.WriteMatrix(group + "D", r.linear_model.D,
                   "SI: 1/kg (tdot rows: m/s^2 per N), 1/(kg m) (omega rows: rad/s^2 per N), 0 "
                   "elsewhere",
                   "u1, u2, u3, u4, u5, u6");
  file.WriteMatrix(group + "K", r.K,
                   "N/m, N/m, N/m, N/rad, N/rad, N/rad, N s/m, N s/m, N s/m, N s/rad, N s/rad, "
                   "N s/rad",
                   kStateColumns);
  // With integral action the closed loop's states are χ and ξ (m s, rad s).
  const std::string loop_columns =
      std::string(kStateColumns) + (r.integral ? ", ξx, ξy, ξz, ξθx, ξθy, ξθz" : "");
  const LqrDesignOf<18>* lqi = r.lqi();
  if (r.lqr || lqi) {
    file.WriteMatrix(
        group + "P", lqi != nullptr ? Eigen::MatrixXd(lqi->P) : Eigen::MatrixXd(r.lqr->P),
        "cost per (state unit)^2 of Q: x'Px with Q in 1/(state unit)^2, R in 1/N^2", loop_columns);
  }
  if (r.integral) {
    file.WriteMatrix(group + "K_integral", r.integral->K_integral,
                     "N/(m s), N/(m s), N/(m s), N/(rad s), N/(rad s), N/(rad s)",
                     "ξx, ξy, ξz, ξθx, ξθy, ξθz");
  }
  file.WriteMatrix(group + "closed_loop_A", r.closed_loop_A,
                   "SI: entry (i, j) in (unit of dz_i/dt)/(unit of z_j); z = t (m), theta (rad), "
                   "tdot (m/s), omega (rad/s)" +
                       std::string(r.integral ? ", xi (m s, rad s)" : ""),
                   loop_columns);
  std::vector<ObservabilityCase> cases = r.observability;
  cases.insert(cases.end(), r.spec_axes.begin(), r.spec_axes.end());
  for (const ObservabilityCase& c : r.spec_axes) {
    Eigen::Matrix<std::int64_t, 1, 4> ranks;  // counts: stored as int64
    ranks << c.rank_added[0], c.rank_added[1], c.rank_added[2], c.total_rank;
    file.WriteIntegerMatrix(group + "observability_ranks/" + CaseName(c), ranks,
                            "1 (rank added by H, HA, HA², and the total, of 18)",
                            "H, HA, HA2, total");
  }
  for (const ObservabilityCase& c : cases) {
    std::string columns;  // one unobservable direction per column
    for (Eigen::Index j = 0; j < c.unobservable_directions.cols(); ++j) {
      columns += (j > 0 ? ", d" : "d") + std::to_string(j + 1);
    }
    file.WriteMatrix(group + "unobservable_directions/" + CaseName(c), c.unobservable_directions,
                     "1 (orthonormal columns; rows x, y, z, thx, thy, thz, vx, vy, vz, wx, wy, "
                     "wz, fx, fy, fz, rx, ry, rz)",
                     columns);
  }
}

}  // namespace

std::string CaseName(const ObservabilityCase& c) {
  std::string name;
  switch (c.observation) {
    case PointObservation::kObserved:
      name = "observed";
      break;
    case PointObservation::kUnobserved:
      name = "unobserved";
      break;
    case PointObservation::kOnlyX:
      name = "only_rx";
      break;
    case PointObservation::kAxes:
      name = "spec_axes";
      break;
  }
  return name + (c.with_force ? "_f" : "_f0");
}

void WriteAnalysis(TraceFile& file, const std::string& group, const AnalysisReport& r) {
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic> indices(1, 6), ranks(3, 6);
  Eigen::MatrixXd eig(r.closed_loop_eigenvalues.size(), 2);  // 12, or 18 with integral action
  // Counts are int64: the rank a scalar, the indices and the ranks
  // added (rows H, HA, HA²) matrices with named columns.
  for (int k = 0; k < 6; ++k) indices(0, k) = r.controllability.indices[k];
  for (int c = 0; c < 6; ++c) {
    for (int k = 0; k < 3; ++k) ranks(k, c) = r.observability[c].rank_added[k];
  }
  for (Eigen::Index k = 0; k < eig.rows(); ++k) {
    eig(k, 0) = r.closed_loop_eigenvalues(k).real();
    eig(k, 1) = r.closed_loop_eigenvalues(k).imag();
  }
  file.WriteInteger(group + "controllability_rank", r.controllability.rank, "1");
  file.WriteIntegerMatrix(group + "controllability_indices", indices, "1",
                          "u1, u2, u3, u4, u5, u6");
  file.WriteMatrix(group + "closed_loop_eigenvalues", eig, "1/s (real, imaginary)",
                   "real, imaginary");
  file.WriteIntegerMatrix(group + "observability_rank_added", ranks, "1",
                          "r observed f = 0, r observed f ≠ 0, r unobserved f = 0, "
                          "r unobserved f ≠ 0, only r_x observed f = 0, only r_x observed f ≠ 0");
  file.WriteString(group + "table1", FormatTable1(r.observability));
  WriteLinearModel(file, group, r);
}

void WriteAnalysisFile(const std::string& path, bool overwrite, const std::string& spec_name,
                       const std::string& version, const std::vector<std::string>& runs,
                       const std::vector<AnalysisReport>& reports) {
  TraceFile file(path, overwrite, spec_name, version);
  for (std::size_t i = 0; i < reports.size(); ++i) {
    WriteAnalysis(file, "/" + runs[i] + "/analysis/", reports[i]);
  }
  file.Commit();
}

}  // namespace stewart
