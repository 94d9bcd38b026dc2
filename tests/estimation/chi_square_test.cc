#include "stewart/estimation/chi_square.h"

#include <cmath>

#include <gtest/gtest.h>

namespace stewart {
namespace {

// P(χ²_k ≤ x) = P(k/2, x/2), the regularised lower incomplete gamma function,
// by its power series Σ_n xⁿ / Γ(a + n + 1) (converges for every x; 200 terms
// reach rounding for x ≤ 30, a ≤ 4.5).
double ChiSquareCdf(int k, double x) {
  const double a = 0.5 * k;
  const double z = 0.5 * x;
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < 200; ++n) {
    term *= z / (a + n);
    sum += term;
  }
  return std::exp(a * std::log(z) - z - std::lgamma(a)) * sum;
}

TEST(ChiSquare, QuantileHasProbability999) {
  for (int k = 1; k <= 9; ++k) {
    const double q = ChiSquareQuantile999(k);
    // Five significant digits: the CDF's slope at the quantile is ≈ 1e-4 per
    // unit, so a rounding of 5e-3 in q moves it by < 1e-6.
    EXPECT_NEAR(ChiSquareCdf(k, q), 0.999, 2e-6) << "dof " << k;
  }
}

TEST(ChiSquare, OutsideTheMeasurementSizesIsNan) {
  EXPECT_TRUE(std::isnan(ChiSquareQuantile999(0)));
  EXPECT_TRUE(std::isnan(ChiSquareQuantile999(10)));
}

}  // namespace
}  // namespace stewart
