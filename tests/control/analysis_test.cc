#include "stewart/control/analysis.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "eigen_matrix_compare.h"
#include "stewart/model/augmented_model.h"
#include "stewart/model/dynamics.h"

namespace stewart {
namespace {

using test::MatrixNear;

const Vector3d kPaperForce(1.0, -0.5, 7.0);  // N, paper section 5.3
const Vector3d kPaperPoint(0.1, 0.0, 0.0);   // m

// Null vectors come from an SVD of O(1)–O(10) data: components that are
// zero in exact arithmetic come out ≈ 1e-15; 1e-10 leaves a wide margin.
constexpr double kDirectionTol = 1e-10;
// The reported rank threshold must sit inside the singular-value gap with
// at least this factor on each side (observed: ≥ 1e6 on both).
constexpr double kGapMargin = 1e3;

// O₃ = [H; HA; HA²] rebuilt here, independently of analysis.cc's row selection.
Eigen::MatrixXd Observability3(const PlatformModel& model, const Vector3d& f, const Vector3d& r,
                               const std::vector<int>& rows) {
  Vector18d x = Vector18d::Zero();
  x.head<6>() = model.home();
  x.segment<3>(state::kForce) = f;
  x.segment<3>(state::kPoint) = r;
  const Matrix18d A = CalcClosedFormJ_xdot_x(model, x, CalcHoverForces(model, model.home()));
  const Matrix9x18d H_full = CalcMeasurementJacobian(model, x);
  Eigen::MatrixXd H(rows.size(), 18);
  for (std::size_t k = 0; k < rows.size(); ++k) H.row(k) = H_full.row(rows[k]);
  Eigen::MatrixXd O(3 * H.rows(), 18);
  O << H, H * A, H * A * A;
  return O;
}

TEST(Observability, ReproducesTable1) {
  const PlatformModel model;
  const std::vector<ObservabilityCase> cases = ReproduceTable1(model, kPaperForce, kPaperPoint);
  ASSERT_EQ(cases.size(), 6u);
  struct Expected {
    PointObservation observation;
    bool with_force;
    std::array<int, 3> rank_added;
    int total;
  };
  const Expected expected[6] = {
      {PointObservation::kObserved, false, {9, 6, 3}, 18},
      {PointObservation::kObserved, true, {9, 6, 3}, 18},
      {PointObservation::kUnobserved, false, {6, 6, 3}, 15},
      {PointObservation::kUnobserved, true, {6, 6, 5}, 17},
      {PointObservation::kOnlyX, false, {7, 6, 3}, 16},
      {PointObservation::kOnlyX, true, {7, 6, 5}, 18},
  };
  for (int c = 0; c < 6; ++c) {
    SCOPED_TRACE("column " + std::to_string(c));
    EXPECT_EQ(cases[c].observation, expected[c].observation);
    EXPECT_EQ(cases[c].with_force, expected[c].with_force);
    EXPECT_EQ(cases[c].rank_added, expected[c].rank_added);
    EXPECT_EQ(cases[c].total_rank, expected[c].total);
    EXPECT_EQ(cases[c].unobservable_directions.rows(), 18);
    EXPECT_EQ(cases[c].unobservable_directions.cols(), 18 - expected[c].total);
    // The threshold lies inside the gap between structural and spurious σ.
    const Eigen::VectorXd& s = cases[c].singular_values;
    ASSERT_EQ(s.size(), 18);
    EXPECT_DOUBLE_EQ(cases[c].tolerance, kObservabilityRankTolerance * s(0));
    EXPECT_GT(s(expected[c].total - 1), kGapMargin * cases[c].tolerance);
    if (expected[c].total < 18) {
      EXPECT_LT(s(expected[c].total), cases[c].tolerance / kGapMargin);
    }
  }
}

TEST(Observability, UnobservedPointWithForceSlidesAlongTheLineOfAction) {
  const PlatformModel model;
  const ObservabilityCase c =
      AnalyzeObservability(model, PointObservation::kUnobserved, kPaperForce, kPaperPoint);
  ASSERT_EQ(c.unobservable_directions.cols(), 1);
  const Vector18d v = c.unobservable_directions.col(0);
  EXPECT_NEAR(v.norm(), 1.0, kDirectionTol);
  // Only the point moves...
  EXPECT_TRUE(MatrixNear(v.head<15>(), Vec<double, 15>::Zero(), kDirectionTol));
  // ...and along f: r + s f exerts the same wrench as r.
  const Vector3d v_r = v.segment<3>(state::kPoint);
  EXPECT_NEAR(std::abs(v_r.dot(kPaperForce)) / (v_r.norm() * kPaperForce.norm()), 1.0,
              kDirectionTol);
  // It is a null vector of O₃ built independently.
  const Eigen::MatrixXd O = Observability3(model, kPaperForce, kPaperPoint, {0, 1, 2, 3, 4, 5});
  EXPECT_LT((O * v).norm(), kDirectionTol);
}

// The unobservable directions V (18 × k) are orthonormal, zero outside the
// last k states (the point coordinates left unmeasured), and, their block
// there being orthogonal, span all of those coordinates.
void ExpectSpanOfTheLastPointCoordinates(const Eigen::MatrixXd& V, int k) {
  ASSERT_EQ(V.cols(), k);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(k, k);
  EXPECT_TRUE(MatrixNear(V.transpose() * V, I, kDirectionTol));
  EXPECT_TRUE(MatrixNear(V.topRows(18 - k), Eigen::MatrixXd::Zero(18 - k, k), kDirectionTol));
  const Eigen::MatrixXd V_r = V.bottomRows(k);
  EXPECT_TRUE(MatrixNear(V_r * V_r.transpose(), I, kDirectionTol));
}

TEST(Observability, UnobservedPointWithoutForceIsTheWholePointBlock) {
  const PlatformModel model;
  const ObservabilityCase c =
      AnalyzeObservability(model, PointObservation::kUnobserved, Vector3d::Zero(), kPaperPoint);
  ExpectSpanOfTheLastPointCoordinates(c.unobservable_directions, 3);
}

TEST(Observability, OnlyXWithoutForceLeavesRyAndRz) {
  const PlatformModel model;
  const ObservabilityCase c =
      AnalyzeObservability(model, PointObservation::kOnlyX, Vector3d::Zero(), kPaperPoint);
  const Eigen::MatrixXd& V = c.unobservable_directions;
  ExpectSpanOfTheLastPointCoordinates(V, 2);
  const Eigen::MatrixXd O =
      Observability3(model, Vector3d::Zero(), kPaperPoint, {0, 1, 2, 3, 4, 5, 6});
  EXPECT_LT((O * V).norm(), kDirectionTol);
}

TEST(Observability, FullRankCasesHaveNoUnobservableDirection) {
  const PlatformModel model;
  for (const Vector3d& f : {Vector3d(Vector3d::Zero()), kPaperForce}) {
    EXPECT_EQ(AnalyzeObservability(model, PointObservation::kObserved, f, kPaperPoint)
                  .unobservable_directions.cols(),
              0);
  }
  EXPECT_EQ(AnalyzeObservability(model, PointObservation::kOnlyX, kPaperForce, kPaperPoint)
                .unobservable_directions.cols(),
            0);
}

TEST(Observability, FormatsTable1AsMarkdown) {
  const PlatformModel model;
  const std::string table = FormatTable1(ReproduceTable1(model, kPaperForce, kPaperPoint));
  EXPECT_NE(table.find("| H | 9 | 9 | 6 | 6 | 7 | 7 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| HA | 6 | 6 | 6 | 6 | 6 | 6 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| HA² | 3 | 3 | 3 | 5 | 3 | 5 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| total | 18 | 18 | 15 | 17 | 16 | 18 |"), std::string::npos) << table;
  EXPECT_NE(table.find("r unobserved, f ≠ 0"), std::string::npos) << table;
}

TEST(Observability, RejectsBadInput) {
  const PlatformModel model;
  EXPECT_THROW(ReproduceTable1(model, Vector3d::Zero(), kPaperPoint), InvalidParameter);
  const Vector3d nan_point(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  try {
    AnalyzeObservability(model, PointObservation::kObserved, kPaperForce, nan_point);
    ADD_FAILURE() << "no exception for a NaN point";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "observability.point");
  }
}

// The spec's point axes select the same rows as Table 1's named cases, so
// their ranks agree ([x, y, z] = observed, [] = unobserved, [x] = only r_x);
// [y] differs from [x] only by which coordinate is measured: with f = 0 the
// two unmeasured coordinates stay unobservable (rank 16 = 18 − 2).
TEST(Observability, SpecPointAxesMatchTheNamedCases) {
  const PlatformModel model;
  const Vector3d f = kPaperForce, r = kPaperPoint;
  const std::pair<std::array<bool, 3>, PointObservation> pairs[] = {
      {{true, true, true}, PointObservation::kObserved},
      {{false, false, false}, PointObservation::kUnobserved},
      {{true, false, false}, PointObservation::kOnlyX}};
  for (const auto& [axes, named] : pairs) {
    for (const Vector3d& force : {Vector3d(Vector3d::Zero()), f}) {
      const ObservabilityCase a = AnalyzeObservability(model, axes, force, r);
      const ObservabilityCase b = AnalyzeObservability(model, named, force, r);
      EXPECT_EQ(a.observation, PointObservation::kAxes);
      EXPECT_EQ(a.rank_added, b.rank_added);
      EXPECT_EQ(a.total_rank, b.total_rank);
    }
  }
  EXPECT_EQ(AnalyzeObservability(model, {false, true, false}, Vector3d::Zero(), r).total_rank, 16);
}

}  // namespace
}  // namespace stewart
