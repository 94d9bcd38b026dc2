// Mathematical constants (C++17 has no std::numbers).
#pragma once

namespace stewart {

/// π to the precision of a double.
inline constexpr double kPi = 3.14159265358979323846;

}  // namespace stewart
