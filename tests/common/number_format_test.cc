#include "stewart/common/number_format.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

namespace stewart {
namespace {

TEST(NumberFormat, ShortestTextReadsBackExactly) {
  for (double v : {0.1, -1e-12, 1.0 / 3.0, 7.0, 1e300, -2.5e-310, 6.02214076e23}) {
    const std::string text = FormatNumber(v);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
  }
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(-1e-12), "-1e-12");
  EXPECT_EQ(FormatNumber(7.0), "7");
}

TEST(NumberFormat, SignificantDigitsNeverPrintATinyNumberAsZero) {
  EXPECT_EQ(FormatNumber(-1e-12, 6), "-1e-12");
  EXPECT_EQ(FormatNumber(0.00123456, 3), "0.00123");
  EXPECT_EQ(FormatNumber(12345.6, 3), "1.23e+04");
  EXPECT_EQ(FormatNumber(2.0, 0), "2");  // clamped to one digit
  EXPECT_EQ(FormatNumber(0.1, 40), FormatNumber(0.1, 17));
}

TEST(NumberFormat, NonFiniteValuesHaveNames) {
  const double inf = std::numeric_limits<double>::infinity();
  for (int digits : {0, 6}) {
    SCOPED_TRACE(digits);
    EXPECT_EQ(digits ? FormatNumber(inf, digits) : FormatNumber(inf), "inf");
    EXPECT_EQ(digits ? FormatNumber(-inf, digits) : FormatNumber(-inf), "-inf");
    EXPECT_EQ(digits ? FormatNumber(std::nan(""), digits) : FormatNumber(std::nan("")), "nan");
  }
}

}  // namespace
}  // namespace stewart
