#include "stewart/control/lqr.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "stewart/model/platform_model.h"

namespace stewart {
namespace {

using Eigen::MatrixXd;

// Newton–Kleinman stops when ‖P_{k+1} − P_k‖ ≤ this·‖P_{k+1}‖: a few ulps of
// P, reached a couple of iterations after the quadratic convergence sets in.
constexpr double kNewtonKleinmanStep = 1e-14;
constexpr int kMaxNewtonKleinman = 100;
// The sign iteration stops when ‖Z_{k+1} − Z_k‖ ≤ this·‖Z_{k+1}‖ (then Z is
// an involution to rounding; one more step refines it).
constexpr double kSignStep = 1e-13;
constexpr int kMaxSignIterations = 100;

std::string Str(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

bool IsHurwitz(const MatrixXd& M) {
  return (Eigen::EigenSolver<MatrixXd>(M, false).eigenvalues().real().array() < 0).all();
}

CareSolution Finish(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                    MatrixXd P, int iterations) {
  CareSolution s;
  s.P = 0.5 * (P + P.transpose());
  s.K = -R.llt().solve(B.transpose() * s.P);
  s.residual = CareResidual(A, B, Q, R, s.P);
  s.iterations = iterations;
  return s;
}

}  // namespace

void LqrWeights::Validate() const {
  for (int i = 0; i < 12; ++i) {
    const double w = state_weights[i];
    const bool pose = i < state::kTwist;
    if (!std::isfinite(w) || w < 0 || (pose && w == 0)) {
      throw InvalidParameter("controller.lqr.state_weights[" + std::to_string(i) + "]",
                             std::string(pose ? "a position or angle weight must be finite and > 0"
                                              : "a velocity weight must be finite and >= 0") +
                                 ", got " + Str(w));
    }
  }
  for (int i = 0; i < 6; ++i) {
    const double w = input_weights[i];
    if (!std::isfinite(w) || !(w > 0)) {
      throw InvalidParameter("controller.lqr.input_weights[" + std::to_string(i) + "]",
                             "must be finite and > 0, got " + Str(w));
    }
  }
}

void LqrWeights::ValidateIntegralWeights() const {
  for (int i = 0; i < 6; ++i) {
    const double w = integral_weights[i];
    if (!std::isfinite(w) || !(w > 0)) {
      throw InvalidParameter("controller.lqr.integral_weights[" + std::to_string(i) + "]",
                             "must be finite and > 0, got " + Str(w));
    }
  }
}

double CareResidual(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                    const MatrixXd& P) {
  const MatrixXd BtP = B.transpose() * P;
  return (A.transpose() * P + P * A - BtP.transpose() * R.llt().solve(BtP) + Q).norm();
}

MatrixXd SolveLyapunov(const MatrixXd& A, const MatrixXd& C) {
  const Eigen::Index n = A.rows();
  const MatrixXd I = MatrixXd::Identity(n, n);
  // vec(Aᵀ X) = (I ⊗ Aᵀ) vec X, vec(X A) = (Aᵀ ⊗ I) vec X (column-major vec).
  MatrixXd L = MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      L.block(i * n, j * n, n, n) += I(i, j) * A.transpose() + A(j, i) * I;
    }
  }
  const Eigen::FullPivLU<MatrixXd> lu(L);
  if (!lu.isInvertible()) {
    throw std::runtime_error("SolveLyapunov: the Lyapunov operator is singular");
  }
  const Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXd>(C.data(), n * n);
  const Eigen::VectorXd x = lu.solve(-c);
  return Eigen::Map<const MatrixXd>(x.data(), n, n);
}

CareSolution SolveCareNewtonKleinman(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                                     const MatrixXd& R, const MatrixXd& K0) {
  if (!IsHurwitz(A + B * K0)) {
    throw std::runtime_error(
        "SolveCareNewtonKleinman: the starting gain does not stabilise A + BK");
  }
  MatrixXd K = K0, P;
  for (int k = 1; k <= kMaxNewtonKleinman; ++k) {
    const MatrixXd Ak = A + B * K;
    MatrixXd next = SolveLyapunov(Ak, Q + K.transpose() * R * K);
    next = 0.5 * (next + next.transpose());
    const bool converged = k > 1 && (next - P).norm() <= kNewtonKleinmanStep * next.norm();
    P = next;
    K = -R.llt().solve(B.transpose() * P);
    if (converged) return Finish(A, B, Q, R, P, k);
  }
  return Finish(A, B, Q, R, P, kMaxNewtonKleinman);
}

CareSolution SolveCareSignFunction(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                                   const MatrixXd& R) {
  const Eigen::Index n = A.rows();
  MatrixXd H(2 * n, 2 * n);
  H << A, -B * R.llt().solve(B.transpose()), -Q, -A.transpose();
  MatrixXd Z = H;
  int k = 0;
  for (bool converged = false; !converged; ++k) {
    if (k == kMaxSignIterations) {
      throw std::runtime_error(
          "SolveCareSignFunction: no convergence (the Hamiltonian has imaginary eigenvalues)");
    }
    const Eigen::PartialPivLU<MatrixXd> lu(Z);
    // Determinant scaling while far from convergence (log |det| avoids overflow).
    const double log_det = lu.matrixLU().diagonal().array().abs().log().sum();
    const double c = k < 8 ? std::exp(-log_det / static_cast<double>(2 * n)) : 1.0;
    const MatrixXd next = 0.5 * (c * Z + lu.inverse() / c);
    converged = (next - Z).norm() <= kSignStep * next.norm();
    Z = next;
  }
  // (W + I) [I; P] = 0: [W12; W22 + I] P = −[W11 + I; W21].
  const MatrixXd I = MatrixXd::Identity(n, n);
  MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << Z.topRightCorner(n, n), Z.bottomRightCorner(n, n) + I;
  rhs << -(Z.topLeftCorner(n, n) + I), -Z.bottomLeftCorner(n, n);
  const MatrixXd P = lhs.colPivHouseholderQr().solve(rhs);
  return Finish(A, B, Q, R, P, k);
}

namespace {

// K, P, the closed loop and the checks of DesignLqr for diagonal Q and R.
template <int n>
LqrDesignOf<n> DesignFromWeights(const Mat<double, n, n>& A, const Mat<double, n, 6>& D,
                                 const MatrixXd& Q, const MatrixXd& R,
                                 const Mat<double, 6, n>& K0) {
  const CareSolution s = SolveCareNewtonKleinman(A, D, Q, R, K0);
  LqrDesignOf<n> design;
  design.K = s.K;
  design.P = s.P;
  design.residual = s.residual;
  design.iterations = s.iterations;
  // The dynamic-size solver serves every state count: it computes the same
  // eigenvalues, bit for bit, as the fixed-size one, and one instantiation
  // of EigenSolver is a large part of this file's compile time.
  design.closed_loop_eigenvalues =
      Eigen::EigenSolver<MatrixXd>(MatrixXd(A + D * design.K)).eigenvalues();
  // The accuracy guard is the residual relative to the size of the terms that
  // cancel in it, ‖Q‖ + ‖AᵀP + PA‖ + ‖P D R⁻¹ Dᵀ P‖ (the normalised residual
  // of Riccati solvers' backward-error analyses): rounding alone leaves a
  // residual of a few ulps of the largest term, so with R ≫ Q (‖PA‖ of order
  // 1e8·‖Q‖) the bound 1e-9·‖Q‖ cannot be met in double precision although P
  // is as accurate as any solver can make it. With comparable weights the
  // three terms are of one size and the guard is the tests' 1e-9·‖Q‖ within
  // a small factor.
  const MatrixXd P = s.P;
  const double term_scale = Q.norm() + (A.transpose() * P + P * A).norm() +
                            (P * D * R.llt().solve(D.transpose() * P)).norm();
  if (!(s.residual <= kCareResidualTolerance * term_scale)) {
    throw std::runtime_error(
        "the Riccati solution is not accurate: residual " + Str(s.residual) + " > " +
        Str(kCareResidualTolerance) +
        " × (‖Q‖ + ‖AᵀP + PA‖ + ‖PDR⁻¹DᵀP‖) = " + Str(kCareResidualTolerance * term_scale));
  }
  if (!(design.closed_loop_eigenvalues.real().array() < 0).all()) {
    throw std::runtime_error("the closed loop A + DK is not stable");
  }
  return design;
}

}  // namespace

LqrDesign DesignLqr(const Matrix12d& A, const Matrix12x6d& D, const LqrWeights& weights,
                    const Mat<double, 6, 12>& K0) {
  weights.Validate();
  const MatrixXd Q = Eigen::Map<const Vector12d>(weights.state_weights.data()).asDiagonal();
  const MatrixXd R = Eigen::Map<const Vector6d>(weights.input_weights.data()).asDiagonal();
  return DesignFromWeights<12>(A, D, Q, R, K0);
}

LqrDesignOf<18> DesignLqi(const Matrix18d& A, const Matrix18x6d& D, const LqrWeights& weights,
                          const Mat<double, 6, 18>& K0) {
  weights.Validate();
  weights.ValidateIntegralWeights();
  Vector18d q;
  q << Eigen::Map<const Vector12d>(weights.state_weights.data()),
      Eigen::Map<const Vector6d>(weights.integral_weights.data());
  const MatrixXd Q = q.asDiagonal();
  const MatrixXd R = Eigen::Map<const Vector6d>(weights.input_weights.data()).asDiagonal();
  return DesignFromWeights<18>(A, D, Q, R, K0);
}

}  // namespace stewart
