// The one number formatter of the project: every number that reaches a
// message, a summary line, a CSV file or a serialised spec goes through it.
#pragma once

#include <string>

namespace stewart {

/// The shortest text that reads back as exactly `v` ("0.1", "-1e-12",
/// "1e+300", "7"); "nan", "inf", "-inf" for the non-finite values.
std::string FormatNumber(double v);

/// `v` to `significant` significant digits (1 … 17, clamped) in the shorter
/// of fixed and scientific notation, like printf's %g ("0.00123", "-1e-12",
/// "1.23e+04"); "nan", "inf", "-inf" for the non-finite values. Never prints
/// a non-zero number as zero.
std::string FormatNumber(double v, int significant);

}  // namespace stewart
