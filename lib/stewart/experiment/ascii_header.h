// The headers of the CSV export in ASCII, as MATLAB's readtable and
// spreadsheets read them: the trace's column names and units keep their
// Unicode (θx, ω, kg·m²), the CSV spells them out ("theta_x", "omega_x",
// "kg*m^2").
#pragma once

#include <string>

namespace stewart {

/// `text` with every non-ASCII symbol the trace uses spelled in ASCII: θ →
/// "theta_", ω → "omega_", ẋ ẏ ż → "xdot" "ydot" "zdot", ² ³ → "^2" "^3",
/// · → "*", − → "-", ≠ → "!=", σ → "sigma", π → "pi", … → "...". Throws
/// std::logic_error naming any other non-ASCII character, so a new
/// symbol cannot slip into a header unnoticed.
std::string AsciiHeader(const std::string& text);

/// "NAME [UNIT]" in ASCII; a column without a unit is "[1]" when it holds
/// numbers, "[-]" when it holds text.
std::string CsvHeaderCell(const std::string& name, const std::string& unit, bool numeric);

}  // namespace stewart
