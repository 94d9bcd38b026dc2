// The linear-quadratic regulator of the platform about its operating point
// (doc/model.md "Design model, sensors, actuators, LQR"): with the controller's
// sign convention δu = K δχ (u = u₀ + K (χ̂ − χ_ref), as for pole placement),
// minimising ∫ δχᵀ Q δχ + δuᵀ R δu dt gives K = −R⁻¹ Dᵀ P, with P the
// stabilising solution of the continuous algebraic Riccati equation (CARE)
//   Aᵀ P + P A − P D R⁻¹ Dᵀ P + Q = 0.
// Two independent solvers: Newton–Kleinman (the design's, started from a
// stabilising gain, Lyapunov equations solved through the Kronecker form) and
// the matrix sign function of the Hamiltonian (the cross-check).
#pragma once

#include <array>
#include <complex>

#include <Eigen/Core>

#include "stewart/control/pole_placement.h"
#include "stewart/model/augmented_model.h"
#include "stewart/model/types.h"

namespace stewart {

/// Diagonal weights of the LQR cost, in the state order t, θ, ṫ, ω and the
/// leg order 1…6. Units: Q_ii in 1/(state unit)², R_ii in 1/N² (only their
/// ratios matter).
struct LqrWeights {
  std::array<double, 12> state_weights{100, 100, 100, 100, 100, 100, 10, 10, 10, 10, 10, 10};
  std::array<double, 6> input_weights{1, 1, 1, 1, 1, 1};
  /// Q's entries of the integrator states ξ (LQI, controller.integral),
  /// order x, y, z, θx, θy, θz, in 1/(m·s)² and 1/(rad·s)². With the
  /// default state and input weights, 1000 puts the integrator modes' real
  /// parts between −1.85 and −2.8 1/s, beside the LQR's own modes (100
  /// leaves one at −0.42).
  std::array<double, 6> integral_weights{1000, 1000, 1000, 1000, 1000, 1000};

  /// Throws InvalidParameter("controller.lqr.state_weights[i]", …) for a
  /// non-finite or negative weight, or a zero weight of a position or angle
  /// (i < 6: the regulated pose must be weighted, which also makes (A, Q^½)
  /// observable and the stabilising solution unique), and
  /// ("controller.lqr.input_weights[i]", …) for one that is not finite and > 0.
  void Validate() const;
  /// Throws InvalidParameter("controller.lqr.integral_weights[i]", …) for an
  /// integral weight that is not finite and > 0 (every integrator state is
  /// weighted, so the augmented (A, Q^½) is observable).
  void ValidateIntegralWeights() const;
};

/// A solution of the CARE with its gain K = −R⁻¹ Bᵀ P (dynamic sizes, so
/// that small textbook systems can be checked too).
struct CareSolution {
  Eigen::MatrixXd P;    // n×n, symmetric
  Eigen::MatrixXd K;    // m×n, δu = K δx
  double residual = 0;  // ‖Aᵀ P + P A − P B R⁻¹ Bᵀ P + Q‖_F
  int iterations = 0;
};

/// ‖Aᵀ P + P A − P B R⁻¹ Bᵀ P + Q‖_F. Does not throw.
double CareResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                    const Eigen::MatrixXd& R, const Eigen::MatrixXd& P);

/// X with Aᵀ X + X A + C = 0, through the Kronecker form
/// (I ⊗ Aᵀ + Aᵀ ⊗ I) vec X = −vec C, solved by LU with full pivoting (n² ≤
/// a few hundred unknowns). Throws std::runtime_error if the operator is
/// singular (A has eigenvalues λ_i + λ_j = 0).
Eigen::MatrixXd SolveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C);

/// Newton–Kleinman: from a stabilising K₀ (A + B K₀ Hurwitz), solve
/// (A + B K_k)ᵀ P_k + P_k (A + B K_k) + Q + K_kᵀ R K_k = 0 and set
/// K_{k+1} = −R⁻¹ Bᵀ P_k until P stops changing (relative 1e-14, at most
/// 100 iterations). Converges monotonically and quadratically to the
/// stabilising solution. Throws std::runtime_error if A + B K₀ is not Hurwitz.
CareSolution SolveCareNewtonKleinman(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                     const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                     const Eigen::MatrixXd& K0);

/// The matrix sign function W = sign(H) of the Hamiltonian
/// H = [A, −B R⁻¹ Bᵀ; −Q, −Aᵀ] by the scaled Newton iteration
/// Z ← (cZ + (cZ)⁻¹)/2, c = |det Z|^{−1/2n}; the stable invariant subspace
/// [I; P] is then the null space of W + I, solved by least squares. Robust to
/// repeated eigenvalues, independent of Newton–Kleinman. Throws
/// std::runtime_error if the iteration does not converge (eigenvalues of H
/// on the imaginary axis).
CareSolution SolveCareSignFunction(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                   const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

/// An LQR design of the platform with kStates states (12: δχ; 18: δχ and
/// the integrator states, the LQI).
template <int kStates>
struct LqrDesignOf {
  Mat<double, 6, kStates> K;        // N/m, N/rad, N·s/m, N·s/rad (and N/(m·s), N/(rad·s))
  Mat<double, kStates, kStates> P;  // the stabilising CARE solution
  double residual = 0;              // ‖Aᵀ P + P A − P D R⁻¹ Dᵀ P + Q‖_F
  int iterations = 0;               // Newton–Kleinman iterations
  Eigen::Matrix<std::complex<double>, kStates, 1> closed_loop_eigenvalues;  // eig(A + D K), 1/s
};
using LqrDesign = LqrDesignOf<12>;

/// Relative bound on the CARE residual. The tests hold the solver to
/// ‖residual‖_F ≤ kCareResidualTolerance·‖Q‖_F on well-scaled weights;
/// DesignLqr's guard measures it against the size of the terms,
/// ‖Q‖ + ‖AᵀP + PA‖ + ‖PDR⁻¹DᵀP‖ (Frobenius), which is what double precision
/// can attain when R and Q differ by many orders of magnitude.
inline constexpr double kCareResidualTolerance = 1e-9;

/// K = −R⁻¹ Dᵀ P for Q = diag(state_weights), R = diag(input_weights), by
/// Newton–Kleinman from the stabilising gain K0 (the pole-placement gain).
/// Validates the weights (InvalidParameter); throws std::runtime_error if the
/// residual exceeds kCareResidualTolerance × (‖Q‖ + ‖AᵀP + PA‖ + ‖PDR⁻¹DᵀP‖)
/// or A + D K is not stable.
LqrDesign DesignLqr(const Matrix12d& A, const Matrix12x6d& D, const LqrWeights& weights,
                    const Mat<double, 6, 12>& K0);

/// The LQI: the same for the plant with integral action (A 18×18, D 18×6,
/// control/integral_action.h) with Q = diag(state_weights,
/// integral_weights), from the stabilising gain K0 (6×18, the pole placement
/// with indices 3). Validates the weights, including the integral weights,
/// and throws as DesignLqr.
LqrDesignOf<18> DesignLqi(const Matrix18d& A, const Matrix18x6d& D, const LqrWeights& weights,
                          const Mat<double, 6, 18>& K0);

}  // namespace stewart
