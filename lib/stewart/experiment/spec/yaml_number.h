// Numbers in YAML 1.2 core-schema syntax ("1.0", "1.0e-8", ".inf", ".nan"),
// written and read without locale. Internal to experiment/spec/.
#pragma once

#include <string>

namespace stewart::spec_detail {

/// The shortest text that reads back as exactly `v`, as a YAML float:
/// FormatNumber(v)'s digits with a ".0" where they would read as an integer
/// ("2.0", "7.0e-5"), ".nan", ".inf", "-.inf".
std::string FormatReal(double v);

/// A YAML float ("1", "-2.5e3", ".5", "+.inf", ".NaN"), correctly rounded;
/// false for anything else (and for a value out of range, such as 1e999).
bool ParseRealText(const std::string& text, double* out);

/// A YAML decimal integer ("42", "-3", "+7") within long long.
bool ParseIntegerText(const std::string& text, long long* out);

}  // namespace stewart::spec_detail
