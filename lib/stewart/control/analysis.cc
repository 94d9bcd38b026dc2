#include "stewart/control/analysis.h"

#include <sstream>

#include <Eigen/Dense>

#include "stewart/model/augmented_model.h"
#include "stewart/model/dynamics.h"

namespace stewart {
namespace {

constexpr int kN = state::kFilterSize;

// Rows of the full H = ∂[l; r]/∂x that each configuration measures.
Eigen::MatrixXd SelectMeasurementRows(const Matrix9x18d& H, PointObservation observation,
                                      const std::array<bool, 3>& axes) {
  switch (observation) {
    case PointObservation::kObserved:
      return H;
    case PointObservation::kUnobserved:
      return H.middleRows<kLegs>(measurement::kLegLengths);
    case PointObservation::kOnlyX: {
      Eigen::MatrixXd rows(kLegs + 1, kN);
      rows << H.middleRows<kLegs>(measurement::kLegLengths), H.row(measurement::kPoint);
      return rows;
    }
    case PointObservation::kAxes: {
      const int n =
          static_cast<int>(axes[0]) + static_cast<int>(axes[1]) + static_cast<int>(axes[2]);
      Eigen::MatrixXd rows(kLegs + n, kN);
      rows.topRows<kLegs>() = H.middleRows<kLegs>(measurement::kLegLengths);
      int k = kLegs;
      for (int a = 0; a < 3; ++a) {
        if (axes[static_cast<std::size_t>(a)]) rows.row(k++) = H.row(measurement::kPoint + a);
      }
      return rows;
    }
  }
  return H;  // unreachable: every enumerator is handled above
}

void RequireFinite(const std::string& field, const Vector3d& v) {
  if (!v.allFinite()) {
    std::ostringstream os;
    os << "must be finite, got (" << v.x() << ", " << v.y() << ", " << v.z() << ")";
    throw InvalidParameter(field, os.str());
  }
}

const char* ObservationName(PointObservation observation) {
  switch (observation) {
    case PointObservation::kObserved:
      return "r observed";
    case PointObservation::kUnobserved:
      return "r unobserved";
    case PointObservation::kOnlyX:
      return "only r_x observed";
    case PointObservation::kAxes:
      return "point axes";
  }
  return "?";
}

std::string CaseLabel(const ObservabilityCase& c) {
  std::string label = ObservationName(c.observation);
  if (c.observation == PointObservation::kAxes) {
    const char* names[3] = {"x", "y", "z"};
    label += " [";
    bool first = true;
    for (int a = 0; a < 3; ++a) {
      if (!c.point_axes[static_cast<std::size_t>(a)]) continue;
      label += std::string(first ? "" : ", ") + names[a];
      first = false;
    }
    label += "]";
  }
  return label;
}

ObservabilityCase Analyze(const PlatformModel& model, PointObservation observation,
                          const std::array<bool, 3>& axes, const Vector3d& f, const Vector3d& r) {
  RequireFinite("observability.force", f);
  RequireFinite("observability.point", r);
  Vector18d x = Vector18d::Zero();
  x.segment<6>(state::kPose) = model.home();
  x.segment<3>(state::kForce) = f;
  x.segment<3>(state::kPoint) = r;
  const Vector6d u0 = CalcHoverForces(model, model.home());
  const Matrix18d A = CalcClosedFormJ_xdot_x(model, x, u0);
  const Eigen::MatrixXd H =
      SelectMeasurementRows(CalcMeasurementJacobian(model, x), observation, axes);

  const Eigen::Index p = H.rows();
  Eigen::MatrixXd O(3 * p, kN);
  O << H, H * A, H * A * A;

  // One absolute threshold for O₁, O₂ and O₃, so that "rank added" compares
  // like with like. At the reference platform the singular values are either
  // ≥ 2.7e-3·σmax(O₃) (structural) or ≤ 3e-18·σmax (rounding of exact
  // zeros); kObservabilityRankTolerance = 1e-9 sits in that gap.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(O, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  const double tolerance = kObservabilityRankTolerance * s(0);

  ObservabilityCase result;
  result.observation = observation;
  result.point_axes = axes;
  result.with_force = !f.isZero(0.0);
  result.tolerance = tolerance;
  result.singular_values = s;
  int previous = 0;
  for (int k = 1; k <= 3; ++k) {
    const Eigen::VectorXd sk = Eigen::JacobiSVD<Eigen::MatrixXd>(O.topRows(k * p)).singularValues();
    const int rank = static_cast<int>((sk.array() > tolerance).count());
    result.rank_added[k - 1] = rank - previous;
    previous = rank;
  }
  result.total_rank = previous;
  // The right singular vectors beyond the rank span the null space of O₃.
  result.unobservable_directions = svd.matrixV().rightCols(kN - result.total_rank);
  return result;
}

}  // namespace

ObservabilityCase AnalyzeObservability(const PlatformModel& model, PointObservation observation,
                                       const Vector3d& f, const Vector3d& r) {
  return Analyze(model, observation, {true, true, true}, f, r);
}

ObservabilityCase AnalyzeObservability(const PlatformModel& model,
                                       const std::array<bool, 3>& point_axes, const Vector3d& f,
                                       const Vector3d& r) {
  return Analyze(model, PointObservation::kAxes, point_axes, f, r);
}

std::vector<ObservabilityCase> ReproduceTable1(const PlatformModel& model, const Vector3d& f,
                                               const Vector3d& r) {
  RequireFinite("observability.force", f);
  RequireFinite("observability.point", r);
  if (f.isZero(0.0)) {
    throw InvalidParameter("observability.force",
                           "the f != 0 columns of Table 1 need a nonzero force, got (0, 0, 0)");
  }
  std::vector<ObservabilityCase> cases;
  for (PointObservation observation :
       {PointObservation::kObserved, PointObservation::kUnobserved, PointObservation::kOnlyX}) {
    cases.push_back(AnalyzeObservability(model, observation, Vector3d::Zero(), r));
    cases.push_back(AnalyzeObservability(model, observation, f, r));
  }
  return cases;
}

std::string FormatTable1(const std::vector<ObservabilityCase>& cases) {
  std::ostringstream os;
  os << "| |";
  for (const ObservabilityCase& c : cases) {
    os << " " << CaseLabel(c) << ", " << (c.with_force ? "f ≠ 0" : "f = 0") << " |";
  }
  os << "\n|---|";
  for (std::size_t k = 0; k < cases.size(); ++k) os << "---|";
  os << "\n";
  const char* row_names[3] = {"H", "HA", "HA²"};
  for (int k = 0; k < 3; ++k) {
    os << "| " << row_names[k] << " |";
    for (const ObservabilityCase& c : cases) os << " " << c.rank_added[k] << " |";
    os << "\n";
  }
  os << "| total |";
  for (const ObservabilityCase& c : cases) os << " " << c.total_rank << " |";
  os << "\n";
  return os.str();
}

}  // namespace stewart
