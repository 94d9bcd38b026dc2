#include "stewart/control/pole_placement.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "stewart/model/platform_model.h"

namespace stewart {
namespace {

constexpr int kStates = 12;
constexpr int kInputs = 6;
constexpr int kBlock = 2;  // every controllability index, hence every canonical block, is 2

// Deviation from the exact canonical structure (D̄ rows 0 / e_iᵀ, Ā first rows
// e_(2i+1)ᵀ) above which the form is not trusted. Rounding gives
// ≈ eps·cond(M) ≈ 1e-15 at the reference platform; 1e-6 only trips when M has
// lost ten digits, i.e. when the pair is all but uncontrollable.
constexpr double kStructureTolerance = 1e-6;

std::string IndicesString(const std::array<int, kInputs>& indices) {
  std::ostringstream os;
  os << "(";
  for (int i = 0; i < kInputs; ++i) os << (i ? ", " : "") << indices[i];
  os << ")";
  return os.str();
}

int NumericalRank(const Eigen::MatrixXd& C, double tolerance) {
  if (C.cols() == 0) return 0;
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(C).singularValues();
  return static_cast<int>((s.array() > tolerance).count());
}

}  // namespace

ControllabilityReport AnalyzeControllability(const Matrix12d& A, const Matrix12x6d& D) {
  // Krylov blocks D, AD, A²D, … until rank 12 or a block adds nothing.
  std::vector<Matrix12x6d> blocks{D};
  Eigen::MatrixXd C = D;
  double sigma_max = 0;
  int rank = 0;
  Eigen::VectorXd s;
  for (int k = 1;; ++k) {
    s = Eigen::JacobiSVD<Eigen::MatrixXd>(C).singularValues();
    sigma_max = s.size() ? s(0) : 0.0;
    const int new_rank =
        static_cast<int>((s.array() > kControllabilityRankTolerance * sigma_max).count());
    const bool stalled = new_rank == rank;
    rank = new_rank;
    if (rank == kStates || stalled || k == kStates) break;
    blocks.push_back(A * blocks.back());
    C.conservativeResize(Eigen::NoChange, C.cols() + kInputs);
    C.rightCols<kInputs>() = blocks.back();
  }

  ControllabilityReport report;
  report.tolerance = kControllabilityRankTolerance * sigma_max;
  report.singular_values = s;
  report.rank = rank;
  report.indices.fill(0);

  // Luenberger scan d₁…d₆, Ad₁…Ad₆, …: once A^k d_i depends on the kept
  // columns so does every later A^(k+j) d_i, so input i is then dropped.
  Eigen::MatrixXd kept(kStates, 0);
  std::array<bool, kInputs> active;
  active.fill(true);
  for (const Matrix12x6d& block : blocks) {
    for (int i = 0; i < kInputs; ++i) {
      if (!active[i] || kept.cols() == kStates) continue;
      Eigen::MatrixXd trial(kStates, kept.cols() + 1);
      trial << kept, block.col(i);
      if (NumericalRank(trial, report.tolerance) > kept.cols()) {
        kept = trial;
        ++report.indices[i];
      } else {
        active[i] = false;
      }
    }
  }
  return report;
}

CanonicalForm CalcCanonicalForm(const Matrix12d& A, const Matrix12x6d& D) {
  CanonicalForm cf;
  for (int i = 0; i < kInputs; ++i) {
    cf.M.col(kBlock * i) = D.col(i);
    cf.M.col(kBlock * i + 1) = A * D.col(i);
  }
  const Eigen::FullPivLU<Matrix12d> lu_M(cf.M);
  if (!lu_M.isInvertible()) {
    throw std::runtime_error(
        "CalcCanonicalForm: M = [d1, A d1, ..., d6, A d6] is singular (rank " +
        std::to_string(lu_M.rank()) + " of 12); the pair (A, D) is not controllable with all "
        "controllability indices 2");
  }
  // The rows of M⁻¹ are needed themselves, not just a solve.
  cf.M_inv = lu_M.inverse();
  for (int i = 0; i < kInputs; ++i) {
    const Eigen::RowVectorXd m_i2 = cf.M_inv.row(kBlock * i + 1);
    cf.T.row(kBlock * i) = m_i2;
    cf.T.row(kBlock * i + 1) = m_i2 * A;
  }
  const Eigen::FullPivLU<Matrix12d> lu_T(cf.T);
  if (!lu_T.isInvertible()) {
    throw std::runtime_error("CalcCanonicalForm: T is singular (rank " +
                             std::to_string(lu_T.rank()) + " of 12)");
  }
  // Ā = T A T⁻¹ as the solve of Āᵀ from Tᵀ Āᵀ = (T A)ᵀ, without forming T⁻¹.
  const Matrix12d TA = cf.T * A;
  cf.A_bar = Eigen::FullPivLU<Matrix12d>(cf.T.transpose()).solve(TA.transpose()).transpose();
  cf.D_bar = cf.T * D;

  // The defining structure of the form; m_i2 d_j = 0 and
  // m_i2 A d_j = δ_ij hold by M⁻¹ M = I, so a miss means M is numerically singular.
  Matrix12x6d D_expected = Matrix12x6d::Zero();
  Matrix12d A_first_rows_expected = Matrix12d::Zero();
  for (int i = 0; i < kInputs; ++i) {
    D_expected(kBlock * i + 1, i) = 1.0;
    A_first_rows_expected(kBlock * i, kBlock * i + 1) = 1.0;
  }
  double a_error = 0;
  for (int i = 0; i < kInputs; ++i) {
    a_error = std::max(a_error, (cf.A_bar.row(kBlock * i) -
                                 A_first_rows_expected.row(kBlock * i)).cwiseAbs().maxCoeff());
  }
  const double d_error = (cf.D_bar - D_expected).cwiseAbs().maxCoeff();
  if (!(d_error <= kStructureTolerance) || !(a_error <= kStructureTolerance)) {
    std::ostringstream os;
    os << "CalcCanonicalForm: canonical structure missed by " << std::max(d_error, a_error)
       << " (> " << kStructureTolerance << "); M is too ill-conditioned";
    throw std::runtime_error(os.str());
  }
  return cf;
}

void ValidatePoles(const std::array<double, 2>& poles) {
  for (int k = 0; k < 2; ++k) {
    if (!std::isfinite(poles[k]) || !(poles[k] < 0)) {
      std::ostringstream os;
      os.precision(10);
      os << "pole " << k + 1 << " must be finite and strictly negative (1/s), got " << poles[k];
      throw InvalidParameter("controller.poles", os.str());
    }
  }
}

PolePlacement PlacePoles(const Matrix12d& A, const Matrix12x6d& D,
                         const std::array<double, 2>& poles) {
  ValidatePoles(poles);
  const ControllabilityReport report = AnalyzeControllability(A, D);
  bool all_two = true;
  for (int mu : report.indices) all_two = all_two && mu == kBlock;
  if (report.rank != kStates || !all_two) {
    throw std::runtime_error(
        "PlacePoles: the pair (A, D) must be controllable with all controllability indices 2, "
        "got rank " + std::to_string(report.rank) + " of 12 and indices " +
        IndicesString(report.indices));
  }

  PolePlacement design;
  design.canonical = CalcCanonicalForm(A, D);
  const CanonicalForm& cf = design.canonical;

  // Target for the second row of every block: the companion row of
  // s² − (λ₁+λ₂) s + λ₁λ₂ in its own block, zeros elsewhere (coupling cancelled).
  const double lambda_sum = poles[0] + poles[1];
  const double lambda_product = poles[0] * poles[1];
  Mat<double, 6, 12> target = Mat<double, 6, 12>::Zero();
  Mat<double, 6, 12> A_bar_second;
  Matrix6d D_bar_second;
  for (int i = 0; i < kInputs; ++i) {
    target(i, kBlock * i) = -lambda_product;
    target(i, kBlock * i + 1) = lambda_sum;
    A_bar_second.row(i) = cf.A_bar.row(kBlock * i + 1);
    D_bar_second.row(i) = cf.D_bar.row(kBlock * i + 1);
  }
  // D̄'s second rows are I up to rounding; solving with them rather than
  // assuming I lands the closed loop on the target to the last digit.
  design.K_bar = D_bar_second.fullPivLu().solve(target - A_bar_second);
  design.K = design.K_bar * cf.T;
  design.closed_loop_eigenvalues = Eigen::EigenSolver<Matrix12d>(A + D * design.K).eigenvalues();
  return design;
}

}  // namespace stewart
