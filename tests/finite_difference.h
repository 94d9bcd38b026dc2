// Central-difference Jacobians for tests: the independent check of every
// analytic or AutoDiff Jacobian in the tree.
#pragma once

#include <type_traits>

#include <Eigen/Core>

namespace stewart::test {

/// The step and the relative tolerance (against max(1, |entry|)) of the model
/// tests, whose functions (χ̇, ẋ, h) take O(1) arguments and have |f| ~ 1–10:
/// truncation h² |f‴| / 6 ≈ 1e-13–1e-10 and rounding eps |f| / h ≈ 2e-10–2e-9,
/// so 1e-6 leaves three orders of margin.
inline constexpr double kCentralDifferenceStep = 1e-6;
inline constexpr double kCentralDifferenceTol = 1e-6;

/// J_f_x ≈ ∂f/∂x at x by central differences, column k
///   (f(x + h_k e_k) − f(x − h_k e_k)) / (2 h_k),
/// for a vector function f of a fixed-size (plain) vector x, with the step
/// h_k of coordinate k taken from `steps`. The error of column k is the
/// truncation h_k² |∂³f/∂x_k³| / 6 plus the rounding eps |f| / h_k.
template <class Function, class Vector>
auto CentralDifferenceJacobian(const Function& f, const Vector& x, const Vector& steps) {
  using Output = typename std::decay_t<decltype(f(x))>::PlainObject;
  using Jacobian = Eigen::Matrix<double, Output::RowsAtCompileTime, Vector::RowsAtCompileTime>;
  static_assert(Vector::ColsAtCompileTime == 1 && Output::ColsAtCompileTime == 1,
                "f maps a vector to a vector");
  Jacobian J;
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    Vector x_plus = x, x_minus = x;
    x_plus(k) += steps(k);
    x_minus(k) -= steps(k);
    const Output f_plus = f(x_plus), f_minus = f(x_minus);
    if (k == 0) J.resize(f_plus.size(), x.size());
    J.col(k) = (f_plus - f_minus) / (2 * steps(k));
  }
  return J;
}

/// The same with one step h for every coordinate.
template <class Function, class Vector>
auto CentralDifferenceJacobian(const Function& f, const Vector& x, double h) {
  return CentralDifferenceJacobian(f, x, Vector(Vector::Constant(x.size(), h)));
}

}  // namespace stewart::test
