// Matrix comparison for tests, returning an AssertionResult that prints the
// worst entry (after drake's common/test_utilities/eigen_matrix_compare.h).
#pragma once

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>
#include <Eigen/Core>

namespace stewart::test {

enum class Compare { kAbsolute, kRelative };

/// |a − b| ≤ tol entrywise (kAbsolute), or ≤ tol · max(1, |b|) (kRelative).
template <typename DA, typename DB>
::testing::AssertionResult MatrixNear(const Eigen::MatrixBase<DA>& a,
                                      const Eigen::MatrixBase<DB>& b, double tol,
                                      Compare mode = Compare::kAbsolute) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure()
           << "size " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x" << b.cols();
  }
  double worst = -1;
  Eigen::Index wi = 0, wj = 0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      const double d = std::abs(double(a(i, j)) - double(b(i, j)));
      const double scale =
          mode == Compare::kRelative ? std::max(1.0, std::abs(double(b(i, j)))) : 1.0;
      const double excess = d / scale;
      if (!(excess <= tol)) {
        if (excess > worst || std::isnan(excess)) {
          worst = excess;
          wi = i;
          wj = j;
        }
      }
    }
  }
  if (worst < 0) return ::testing::AssertionSuccess();
  std::ostringstream os;
  os.precision(17);
  os << "entry (" << wi << "," << wj << "): " << a(wi, wj) << " vs " << b(wi, wj) << ", error "
     << worst << " > tol " << tol;
  return ::testing::AssertionFailure() << os.str();
}

}  // namespace stewart::test
