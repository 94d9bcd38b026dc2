// Local observability of the 18-state filter model at the operating point
// (paper section 5.3, Table 1), and the directions that stay unobservable.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stewart/model/platform_model.h"
#include "stewart/model/types.h"

namespace stewart {

/// Which components of the force point r are measured besides the six legs.
enum class PointObservation {
  kObserved,    // all of r: y = [l; r] (9 rows of H)
  kUnobserved,  // none: y = l (6 rows)
  kOnlyX,       // r_x only: y = [l; r_x] (7 rows)
  kAxes,        // the coordinates of ObservabilityCase::point_axes (sensors.point_axes)
};

/// One column of Table 1.
struct ObservabilityCase {
  PointObservation observation = PointObservation::kObserved;
  bool with_force = false;  // f ≠ 0
  /// kAxes: which of r_x, r_y, r_z are measured (the spec's sensors.point_axes).
  std::array<bool, 3> point_axes{true, true, true};
  /// Rank each block row adds: rank(O₁), rank(O₂) − rank(O₁), rank(O₃) − rank(O₂),
  /// with O₁ = H, O₂ = [H; HA], O₃ = [H; HA; HA²].
  std::array<int, 3> rank_added{};
  int total_rank = 0;    // rank(O₃), of 18
  double tolerance = 0;  // absolute singular-value threshold used for all three ranks
  /// Orthonormal basis (18 × (18 − total_rank)) of the null space of O₃ in
  /// filter-state coordinates [q; q̇; f; r]: the locally unobservable directions.
  Eigen::MatrixXd unobservable_directions;
  Eigen::VectorXd singular_values;  // of O₃, descending (18)
};

/// Relative rank threshold of AnalyzeObservability, times σ_max(O₃). At the
/// reference platform and the paper's load (f = (1, −0.5, 7) N, r =
/// (0.1, 0, 0) m) the smallest structural singular value of O₃ is
/// ≈ 2.7e-3·σ_max (σ_max ≈ 5.8 with f = 0, ≈ 16.4 with f ≠ 0) and the largest
/// spurious one ≈ 3e-18·σ_max (exact zeros up to rounding); 1e-9 sits in the
/// gap with six orders of margin on the structural side.
inline constexpr double kObservabilityRankTolerance = 1e-9;

/// Observability ranks of the filter model linearised at x = [q₀; 0; f; r]
/// (home pose, at rest) with u = u₀ (hover forces): A = ∂ẋ/∂x (18×18) from
/// CalcClosedFormJ_xdot_x, H the rows of CalcMeasurementJacobian that
/// `observation` keeps. f in N, r in m (both in W). with_force is f ≠ 0.
/// Throws InvalidParameter if f or r is not finite.
ObservabilityCase AnalyzeObservability(const PlatformModel& model, PointObservation observation,
                                       const Vector3d& f, const Vector3d& r);

/// The same for any measured subset of the point's coordinates (a spec's
/// sensors.point_axes): observation kAxes, H = the leg rows and the rows of
/// the measured coordinates. Throws as above.
ObservabilityCase AnalyzeObservability(const PlatformModel& model,
                                       const std::array<bool, 3>& point_axes, const Vector3d& f,
                                       const Vector3d& r);

/// The six columns of Table 1 in the paper's order: observed f = 0, observed
/// f ≠ 0 (the paper prints one "observed" column; both are given), unobserved
/// f = 0, unobserved f ≠ 0, only r_x f = 0, only r_x f ≠ 0. `f` (N) is the
/// nonzero force of the f ≠ 0 columns (paper: (1, −0.5, 7)), `r` (m) the
/// point (paper: (0.1, 0, 0)). Throws InvalidParameter if f is zero or f or
/// r is not finite.
std::vector<ObservabilityCase> ReproduceTable1(const PlatformModel& model, const Vector3d& f,
                                               const Vector3d& r);

/// A Markdown table laid out like the paper's Table 1: rows H, HA, HA² (rank
/// added) and the total, one column per case. Does not throw.
std::string FormatTable1(const std::vector<ObservabilityCase>& cases);

}  // namespace stewart
