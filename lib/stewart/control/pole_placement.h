// Controllability analysis and multi-input pole placement through the
// controllable canonical (Luenberger) form (paper eqs 22–28).
#pragma once

#include <array>
#include <complex>

#include <Eigen/Core>

#include "stewart/model/augmented_model.h"
#include "stewart/model/types.h"

namespace stewart {

/// Outcome of the controllability test of (A, D).
struct ControllabilityReport {
  int rank = 0;  // rank of the controllability matrix C = [D, AD, …, A^(k−1) D]
  /// Luenberger controllability indices μ₁ … μ₆: scanning d₁…d₆, Ad₁…Ad₆,
  /// A²d₁, … and keeping the columns independent of those already kept, μ_i
  /// is the number kept for input i. Their sum equals `rank`.
  std::array<int, 6> indices{};
  double tolerance = 0;  // absolute singular-value threshold used for every rank decision
  Eigen::VectorXd singular_values;  // of C, descending
};

/// Rank of the controllability matrix of the 12-state, 6-input pair (A, D)
/// and its controllability indices (paper, preceding eq 22). Powers of
/// A are added one block at a time until the rank reaches 12 or a block adds
/// nothing (then no later block can). The rank threshold is
/// kControllabilityRankTolerance · σ_max(C). Does not throw.
ControllabilityReport AnalyzeControllability(const Matrix12d& A, const Matrix12x6d& D);

/// Relative rank threshold of AnalyzeControllability, times σ_max(C). At the
/// reference home pose the twelve singular values of [D AD] lie in
/// [0.41, 2.31] (σ_min ≈ 0.18·σ_max), while a dependent column (e.g. a zero
/// input column, or exact dependencies) leaves σ ≲ 1e-15·σ_max from rounding
/// alone; 1e-9 sits in that gap with six orders of margin either side.
inline constexpr double kControllabilityRankTolerance = 1e-9;

/// State and input matrices of the plant with integral action (18 states:
/// δχ and the six integrator states ξ, control/integral_action.h).
using Matrix18x6d = Mat<double, 18, 6>;

/// The controllable canonical form for controllability indices all μ =
/// kIndex (paper eqs 22–28 for μ = 2, the 12-state plant; μ = 3 for the
/// plant with integral action, doc/model.md "Integral action").
template <int kIndex>
struct CanonicalFormOf {
  static constexpr int kStates = 6 * kIndex;
  using Square = Mat<double, kStates, kStates>;
  using Input = Mat<double, kStates, 6>;
  Square M;      // [d₁, A d₁, …, A^(μ−1) d₁, d₂, …, A^(μ−1) d₆]
  Square M_inv;  // rows m_i1 … m_iμ for every input i
  Square T;      // rows m_iμ, m_iμ A, …, m_iμ A^(μ−1) for every input i
  Square A_bar;  // T A T⁻¹: row r < μ−1 of block i is e_(μi+r+1)ᵀ, its last row the coupling
  Input D_bar;  // T D: block i is zero but its last row, e_iᵀ
};
using CanonicalForm = CanonicalFormOf<2>;

/// Builds M, M⁻¹, T, Ā = T A T⁻¹ and D̄ = T D (12×12, 12×6) for the pair
/// (A, D) and checks the structure of D̄ and of the first rows of Ā.
/// Throws std::runtime_error if M or T is singular (the pair is not
/// controllable with all indices 2) or if the structure is missed by more
/// than 1e-6 (M too ill-conditioned to trust).
CanonicalForm CalcCanonicalForm(const Matrix12d& A, const Matrix12x6d& D);
/// The same with indices all 3 for an 18-state pair (18×18, 18×6), e.g.
/// the plant with integral action. Throws as above.
CanonicalFormOf<3> CalcCanonicalForm(const Matrix18d& A, const Matrix18x6d& D);

/// The designed state feedback δu = K δz of a pair with indices all kIndex
/// (z = δχ for kIndex 2; z = [δχ; ξ] for 3).
template <int kIndex>
struct PolePlacementOf {
  static constexpr int kStates = 6 * kIndex;
  Mat<double, 6, kStates>
      K;  // physical gain K = K̄ T (N/m, N/rad, N·s/m, N·s/rad; N/(m·s), N/(rad·s))
  Mat<double, 6, kStates> K_bar;  // gain in canonical coordinates
  CanonicalFormOf<kIndex> canonical;
  Eigen::Matrix<std::complex<double>, kStates, 1> closed_loop_eigenvalues;  // eig(A + D K), 1/s
};
using PolePlacement = PolePlacementOf<2>;

/// Throws InvalidParameter("controller.poles", …) unless both poles are finite
/// and strictly negative (1/s); the message shows the offending value.
void ValidatePoles(const std::array<double, 2>& poles);

/// State feedback K (6×12) with eig(A + D K) = {λ₁ (×6), λ₂ (×6)} for
/// poles = (λ₁, λ₂) (1/s, real, strictly negative; they may be equal), by the
/// canonical form (paper eqs 22–28): K̄ makes every 2×2 block of Ā + D̄ K̄
/// the companion matrix [0 1; −λ₁λ₂ λ₁+λ₂] and cancels all coupling between
/// blocks; K = K̄ T. Throws InvalidParameter (see ValidatePoles) for bad
/// poles and std::runtime_error, naming the rank and the indices, when (A, D)
/// is not controllable with all controllability indices 2.
PolePlacement PlacePoles(const Matrix12d& A, const Matrix12x6d& D,
                         const std::array<double, 2>& poles);

/// State feedback K (6×18) with eig(A + D K) = {λ₁, λ₂, λ₃ (×6 each)} for
/// an 18-state pair with controllability indices all 3 (the plant with
/// integral action), poles = (λ₁, λ₂, λ₃) in 1/s: every 3×3 block of
/// Ā + D̄ K̄ becomes the companion matrix of (s − λ₁)(s − λ₂)(s − λ₃) and
/// the coupling between blocks is cancelled; K = K̄ T. The poles are not
/// validated here (ValidateIntegralPole, control/integral_action.h, does it
/// for the spec). Throws std::runtime_error when the pair is not controllable
/// with all indices 3 (see CalcCanonicalForm).
PolePlacementOf<3> PlacePoles(const Matrix18d& A, const Matrix18x6d& D,
                              const std::array<double, 3>& poles);

}  // namespace stewart
