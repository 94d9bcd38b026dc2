// Quantiles of the χ² distribution for the consistency checks of the filters
// (doc/model.md "Divergence and consistency"): a consistent filter's NIS is
// χ²-distributed with as many degrees of freedom as rows measured.
#pragma once

#include <limits>

namespace stewart {

/// The 99.9 % quantile of χ² with `dof` degrees of freedom (1 … 9, the rows
/// a measurement y = [l₁ … l₆; r] can have): P(χ² ≤ q) = 0.999. NaN outside
/// 1 … 9. Values to five significant digits, checked against the regularised
/// incomplete gamma function by tests/estimation/chi_square_test.cc.
inline double ChiSquareQuantile999(int dof) {
  constexpr double kQuantiles[] = {10.828, 13.816, 16.266, 18.467, 20.515,
                                   22.458, 24.322, 26.124, 27.877};
  if (dof < 1 || dof > 9) return std::numeric_limits<double>::quiet_NaN();
  return kQuantiles[dof - 1];
}

}  // namespace stewart
