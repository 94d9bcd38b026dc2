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
constexpr int kBlock = 2;  // the plant's controllability indices, hence its canonical blocks

// Deviation from the exact canonical structure (D̄ rows 0 / e_iᵀ, Ā's shift
// rows e_(μi+k+1)ᵀ) above which the form is not trusted. Rounding gives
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

namespace {

// The canonical form of a pair with controllability indices all kIndex
// (CalcCanonicalForm's contract).
template <int kIndex>
CanonicalFormOf<kIndex> BuildCanonicalForm(const typename CanonicalFormOf<kIndex>::Square& A,
                                           const typename CanonicalFormOf<kIndex>::Input& D) {
  using Form = CanonicalFormOf<kIndex>;
  using Square = typename Form::Square;
  using Input = typename Form::Input;
  constexpr int n = Form::kStates;
  Form cf;
  for (int i = 0; i < kInputs; ++i) {
    cf.M.col(kIndex * i) = D.col(i);
    for (int k = 1; k < kIndex; ++k) cf.M.col(kIndex * i + k) = A * cf.M.col(kIndex * i + k - 1);
  }
  const Eigen::FullPivLU<Square> lu_M(cf.M);
  if (!lu_M.isInvertible()) {
    throw std::runtime_error(
        "CalcCanonicalForm: M = [d1, A d1, ..., A^" + std::to_string(kIndex - 1) +
        " d6] is singular (rank " + std::to_string(lu_M.rank()) + " of " + std::to_string(n) +
        "); the pair (A, D) is not controllable with all controllability indices " +
        std::to_string(kIndex));
  }
  // The rows of M⁻¹ are needed themselves, not just a solve.
  cf.M_inv = lu_M.inverse();
  for (int i = 0; i < kInputs; ++i) {
    Eigen::RowVectorXd row = cf.M_inv.row(kIndex * i + kIndex - 1);  // m_iμ
    cf.T.row(kIndex * i) = row;
    for (int k = 1; k < kIndex; ++k) {
      row = row * A;
      cf.T.row(kIndex * i + k) = row;
    }
  }
  const Eigen::FullPivLU<Square> lu_T(cf.T);
  if (!lu_T.isInvertible()) {
    throw std::runtime_error("CalcCanonicalForm: T is singular (rank " +
                             std::to_string(lu_T.rank()) + " of " + std::to_string(n) + ")");
  }
  // Ā = T A T⁻¹ as the solve of Āᵀ from Tᵀ Āᵀ = (T A)ᵀ, without forming T⁻¹.
  const Square TA = cf.T * A;
  cf.A_bar = Eigen::FullPivLU<Square>(cf.T.transpose()).solve(TA.transpose()).transpose();
  cf.D_bar = cf.T * D;

  // The defining structure of the form; m_iμ A^k d_j = 0 for k < μ − 1 and
  // m_iμ A^(μ−1) d_j = δ_ij hold by M⁻¹ M = I, so a miss means M is
  // numerically singular.
  Input D_expected = Input::Zero();
  Square A_shift_expected = Square::Zero();
  for (int i = 0; i < kInputs; ++i) {
    D_expected(kIndex * i + kIndex - 1, i) = 1.0;
    for (int k = 0; k + 1 < kIndex; ++k) A_shift_expected(kIndex * i + k, kIndex * i + k + 1) = 1.0;
  }
  double a_error = 0;
  for (int i = 0; i < kInputs; ++i) {
    for (int k = 0; k + 1 < kIndex; ++k) {
      const int row = kIndex * i + k;
      a_error =
          std::max(a_error, (cf.A_bar.row(row) - A_shift_expected.row(row)).cwiseAbs().maxCoeff());
    }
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

// K̄ making the last row of every block of Ā + D̄ K̄ the companion row of
// Π_j (s − poles_j) in its own block, zeros elsewhere (coupling cancelled),
// and K = K̄ T, for a pair already known to have all indices kIndex.
template <int kIndex>
PolePlacementOf<kIndex> PlaceOnCanonicalForm(const typename CanonicalFormOf<kIndex>::Square& A,
                                             const typename CanonicalFormOf<kIndex>::Input& D,
                                             const std::array<double, kIndex>& poles) {
  constexpr int n = CanonicalFormOf<kIndex>::kStates;
  PolePlacementOf<kIndex> design;
  design.canonical = BuildCanonicalForm<kIndex>(A, D);
  const CanonicalFormOf<kIndex>& cf = design.canonical;

  // Coefficients c_0 … c_μ (c_μ = 1) of Π_j (s − λ_j), multiplied out one
  // root at a time; the companion row is −(c_0, …, c_(μ−1)). For μ = 2 it is
  // (−λ₁λ₂, λ₁+λ₂).
  std::array<double, kIndex + 1> c{};
  c[0] = 1.0;
  for (int j = 0; j < kIndex; ++j) {
    for (int k = j + 1; k >= 0; --k) c[k] = (k > 0 ? c[k - 1] : 0.0) - poles[j] * c[k];
  }
  Mat<double, 6, n> target = Mat<double, 6, n>::Zero();
  Mat<double, 6, n> A_bar_last;
  Matrix6d D_bar_last;
  for (int i = 0; i < kInputs; ++i) {
    for (int k = 0; k < kIndex; ++k) target(i, kIndex * i + k) = -c[k];
    A_bar_last.row(i) = cf.A_bar.row(kIndex * i + kIndex - 1);
    D_bar_last.row(i) = cf.D_bar.row(kIndex * i + kIndex - 1);
  }
  // D̄'s last rows are I up to rounding; solving with them rather than
  // assuming I lands the closed loop on the target to the last digit.
  design.K_bar = D_bar_last.fullPivLu().solve(target - A_bar_last);
  design.K = design.K_bar * cf.T;
  // The dynamic-size solver serves every state count: it computes the same
  // eigenvalues, bit for bit, as the fixed-size one, and one instantiation
  // of EigenSolver is a large part of this file's compile time.
  design.closed_loop_eigenvalues =
      Eigen::EigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(A + D * design.K)).eigenvalues();
  return design;
}

}  // namespace

CanonicalForm CalcCanonicalForm(const Matrix12d& A, const Matrix12x6d& D) {
  return BuildCanonicalForm<2>(A, D);
}

CanonicalFormOf<3> CalcCanonicalForm(const Matrix18d& A, const Matrix18x6d& D) {
  return BuildCanonicalForm<3>(A, D);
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
        "got rank " +
        std::to_string(report.rank) + " of 12 and indices " + IndicesString(report.indices));
  }

  return PlaceOnCanonicalForm<2>(A, D, poles);
}

PolePlacementOf<3> PlacePoles(const Matrix18d& A, const Matrix18x6d& D,
                              const std::array<double, 3>& poles) {
  return PlaceOnCanonicalForm<3>(A, D, poles);
}

}  // namespace stewart
