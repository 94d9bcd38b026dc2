#include "stewart/common/number_format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace stewart {
namespace {

const char* NonFinite(double v) {
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

}  // namespace

std::string FormatNumber(double v) {
  if (!std::isfinite(v)) return NonFinite(v);
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  return std::string(buf, res.ptr);
}

std::string FormatNumber(double v, int significant) {
  if (!std::isfinite(v)) return NonFinite(v);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", std::clamp(significant, 1, 17), v);
  return buf;
}

}  // namespace stewart
