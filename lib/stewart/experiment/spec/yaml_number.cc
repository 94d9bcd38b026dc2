#include "stewart/experiment/spec/yaml_number.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>

#include "stewart/common/number_format.h"

namespace stewart::spec_detail {
namespace {

// Fuzz fix: libstdc++'s std::regex matched recursively, a few stack frames
// per character, and overflowed the stack (SIGSEGV) on a number of ~50 000
// digits. The matchers below are loops, but no number needs this many
// characters: longer text is still not a number.
constexpr std::size_t kMaxNumberText = 1000;

// The grammars of YAML 1.2's core schema, matched by hand: std::regex
// objects would be compiled at every start, a quarter of a short run's
// start-up (doc/benchmarks.md, "Measurements behind design choices"):
//   float  [-+]? ( \.[0-9]+ | [0-9]+ ( \.[0-9]* )? ) ( [eE] [-+]? [0-9]+ )?
//   inf    [-+]? \. ( inf | Inf | INF )
//   nan    \. ( nan | NaN | NAN )
//   int    [-+]? [0-9]+
// tests/experiment/yaml_number_test.cc checks them against those regular
// expressions on every short string of the characters involved.
class Cursor {
 public:
  explicit Cursor(std::string_view text) : text_(text) {}
  bool AtEnd() const { return i_ == text_.size(); }
  bool Take(char c) {
    if (AtEnd() || text_[i_] != c) return false;
    ++i_;
    return true;
  }
  bool TakeSign() { return Take('+') || Take('-'); }
  /// Consumes [0-9]*; true when at least one digit was there.
  bool TakeDigits() {
    const std::size_t start = i_;
    while (!AtEnd() && text_[i_] >= '0' && text_[i_] <= '9') ++i_;
    return i_ > start;
  }
  /// Consumes the rest when it is one of the three spellings.
  bool TakeRestIsOneOf(std::string_view a, std::string_view b, std::string_view c) {
    const std::string_view rest = text_.substr(i_);
    if (rest != a && rest != b && rest != c) return false;
    i_ = text_.size();
    return true;
  }

 private:
  std::string_view text_;
  std::size_t i_ = 0;
};

bool IsYamlInf(std::string_view text) {
  Cursor c(text);
  c.TakeSign();
  return c.Take('.') && c.TakeRestIsOneOf("inf", "Inf", "INF");
}

bool IsYamlNan(std::string_view text) {
  Cursor c(text);
  return c.Take('.') && c.TakeRestIsOneOf("nan", "NaN", "NAN");
}

bool IsYamlFloat(std::string_view text) {
  Cursor c(text);
  c.TakeSign();
  if (c.Take('.')) {
    if (!c.TakeDigits()) return false;
  } else {
    if (!c.TakeDigits()) return false;
    if (c.Take('.')) c.TakeDigits();
  }
  if (c.Take('e') || c.Take('E')) {
    c.TakeSign();
    if (!c.TakeDigits()) return false;
  }
  return c.AtEnd();
}

bool IsYamlInteger(std::string_view text) {
  Cursor c(text);
  c.TakeSign();
  return c.TakeDigits() && c.AtEnd();
}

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
  if (IsYamlInf(text)) {
    *out = text[0] == '-' ? -std::numeric_limits<double>::infinity()
                          : std::numeric_limits<double>::infinity();
    return true;
  }
  if (IsYamlNan(text)) {
    *out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (!IsYamlFloat(text)) return false;
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);
  const char* last = text.data() + text.size();
  const auto res = std::from_chars(first, last, *out);
  // Out of range (1e999) is reported as such rather than silently clamped.
  return res.ec == std::errc() && res.ptr == last;
}

bool ParseIntegerText(const std::string& text, long long* out) {
  if (text.size() > kMaxNumberText) return false;
  if (!IsYamlInteger(text)) return false;
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);
  const char* last = text.data() + text.size();
  const auto res = std::from_chars(first, last, *out);
  return res.ec == std::errc() && res.ptr == last;
}

}  // namespace stewart::spec_detail
