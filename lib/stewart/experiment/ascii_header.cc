#include "stewart/experiment/ascii_header.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace stewart {

std::string AsciiHeader(const std::string& text) {
  static const std::pair<const char*, const char*> kSpelled[] = {
      {"θ", "theta_"}, {"ω", "omega_"}, {"ẋ", "xdot"}, {"ẏ", "ydot"}, {"ż", "zdot"},
      {"²", "^2"},     {"³", "^3"},     {"·", "*"},    {"−", "-"},    {"≠", "!="},
      {"σ", "sigma"},  {"π", "pi"},     {"…", "..."},
  };
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      out += text[i++];
      continue;
    }
    bool found = false;
    for (const auto& [symbol, ascii] : kSpelled) {
      const std::string s = symbol;
      if (text.compare(i, s.size(), s) == 0) {
        out += ascii;
        i += s.size();
        found = true;
        break;
      }
    }
    if (!found) {
      throw std::logic_error("no ASCII spelling for a character of '" + text + "'");
    }
  }
  return out;
}

std::string CsvHeaderCell(const std::string& name, const std::string& unit, bool numeric) {
  const std::string u = unit.empty() ? (numeric ? "1" : "-") : unit;
  return AsciiHeader(name) + " [" + AsciiHeader(u) + "]";
}

}  // namespace stewart
