#include "stewart/experiment/spec/yaml_number.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <regex>

#include "stewart/model/number_format.h"

namespace stewart::spec_detail {
namespace {

// Fuzz fix: libstdc++'s std::regex matches recursively, a few stack frames
// per character, and overflowed the stack (SIGSEGV) on a number of ~50 000
// digits. No number needs this many characters: longer text is not a number.
constexpr std::size_t kMaxNumberText = 1000;

}  // namespace

std::string FormatReal(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  std::string s = FormatNumber(v);  // shortest round trip: "7", "0.25", "7e-05", "1e+300"
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::string mantissa = s.substr(0, e);
    if (mantissa.find('.') == std::string::npos) mantissa += ".0";
    return mantissa + "e" + std::to_string(std::stoi(s.substr(e + 1)));
  }
  if (s.find('.') == std::string::npos) s += ".0";
  return s;
}

bool ParseRealText(const std::string& text, double* out) {
  if (text.size() > kMaxNumberText) return false;
  static const std::regex kFloat(R"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?)");
  static const std::regex kInf(R"([-+]?\.(inf|Inf|INF))");
  static const std::regex kNan(R"(\.(nan|NaN|NAN))");
  if (std::regex_match(text, kInf)) {
    *out = text[0] == '-' ? -std::numeric_limits<double>::infinity()
                          : std::numeric_limits<double>::infinity();
    return true;
  }
  if (std::regex_match(text, kNan)) {
    *out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (!std::regex_match(text, kFloat)) return false;
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);
  const char* last = text.data() + text.size();
  const auto res = std::from_chars(first, last, *out);
  // Out of range (1e999) is reported as such rather than silently clamped.
  return res.ec == std::errc() && res.ptr == last;
}

bool ParseIntegerText(const std::string& text, long long* out) {
  if (text.size() > kMaxNumberText) return false;
  static const std::regex kInt(R"([-+]?[0-9]+)");
  if (!std::regex_match(text, kInt)) return false;
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);
  const char* last = text.data() + text.size();
  const auto res = std::from_chars(first, last, *out);
  return res.ec == std::errc() && res.ptr == last;
}

}  // namespace stewart::spec_detail
