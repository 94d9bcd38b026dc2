// The YAML 1.2 core-schema number grammars of experiment/spec/yaml_number.cc,
// matched there by hand, against the regular expressions they replace
// (std::regex here as the independent reference), on every string of up to
// four characters over the characters those grammars use, and on random
// longer ones.
#include "stewart/experiment/spec/yaml_number.h"

#include <charconv>
#include <cmath>
#include <functional>
#include <random>
#include <regex>
#include <string>

#include <gtest/gtest.h>

namespace stewart::spec_detail {
namespace {

const std::string kAlphabet = "+-.019eEinfINFaN x";

// ParseRealText's contract by the regular expressions: whether `text` is a
// YAML float, and its value.
bool ReferenceReal(const std::string& text, double* out) {
  static const std::regex kFloat(R"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?)");
  static const std::regex kInf(R"([-+]?\.(inf|Inf|INF))");
  static const std::regex kNan(R"(\.(nan|NaN|NAN))");
  if (std::regex_match(text, kInf)) {
    *out = text[0] == '-' ? -INFINITY : INFINITY;
    return true;
  }
  if (std::regex_match(text, kNan)) {
    *out = NAN;
    return true;
  }
  if (!std::regex_match(text, kFloat)) return false;
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);
  const auto res = std::from_chars(first, text.data() + text.size(), *out);
  return res.ec == std::errc() && res.ptr == text.data() + text.size();
}

bool ReferenceInteger(const std::string& text, long long* out) {
  static const std::regex kInt(R"([-+]?[0-9]+)");
  if (!std::regex_match(text, kInt)) return false;
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);
  const auto res = std::from_chars(first, text.data() + text.size(), *out);
  return res.ec == std::errc() && res.ptr == text.data() + text.size();
}

void ExpectSameAsReference(const std::string& text) {
  double got = 0, want = 0;
  const bool is_real = ParseRealText(text, &got);
  ASSERT_EQ(is_real, ReferenceReal(text, &want)) << '"' << text << '"';
  if (is_real && !(std::isnan(got) && std::isnan(want))) {
    ASSERT_EQ(got, want) << '"' << text << '"';
  }
  long long got_int = 0, want_int = 0;
  const bool is_int = ParseIntegerText(text, &got_int);
  ASSERT_EQ(is_int, ReferenceInteger(text, &want_int)) << '"' << text << '"';
  if (is_int) {
    ASSERT_EQ(got_int, want_int) << '"' << text << '"';
  }
}

TEST(YamlNumber, EveryShortStringAsTheRegularExpressions) {
  std::string text;
  // All strings of length 0 … 4 over the alphabet: 18⁴ + … = 111 151.
  std::function<void(int)> extend = [&](int left) {
    ExpectSameAsReference(text);
    if (left == 0) return;
    for (char c : kAlphabet) {
      text.push_back(c);
      extend(left - 1);
      text.pop_back();
    }
  };
  extend(4);
}

TEST(YamlNumber, RandomLongerStringsAsTheRegularExpressions) {
  std::mt19937 rng(16);
  std::uniform_int_distribution<int> length(5, 24);
  // Mostly digits, so that long strings are often numbers.
  const std::string digits_heavy = kAlphabet + "0123456789012345678901234567890123456789";
  std::uniform_int_distribution<std::size_t> pick(0, digits_heavy.size() - 1);
  for (int n = 0; n < 20000; ++n) {
    std::string text(length(rng), ' ');
    for (char& c : text) c = digits_heavy[pick(rng)];
    ExpectSameAsReference(text);
  }
}

TEST(YamlNumber, SpellingsAndValues) {
  double v = 0;
  EXPECT_TRUE(ParseRealText("-2.5e3", &v));
  EXPECT_EQ(v, -2500.0);
  EXPECT_TRUE(ParseRealText(".5", &v));
  EXPECT_EQ(v, 0.5);
  EXPECT_TRUE(ParseRealText("7.", &v));
  EXPECT_EQ(v, 7.0);
  EXPECT_TRUE(ParseRealText("+.INF", &v));
  EXPECT_EQ(v, INFINITY);
  EXPECT_TRUE(ParseRealText(".NaN", &v));
  EXPECT_TRUE(std::isnan(v));
  EXPECT_FALSE(ParseRealText("1e999", &v));  // out of range, not clamped
  EXPECT_FALSE(ParseRealText("-.nan", &v));  // no sign on nan
  EXPECT_FALSE(ParseRealText("1e", &v));
  EXPECT_FALSE(ParseRealText(".", &v));
  EXPECT_FALSE(ParseRealText(std::string(1001, '1'), &v));  // longer than any number
  long long i = 0;
  EXPECT_TRUE(ParseIntegerText("+7", &i));
  EXPECT_EQ(i, 7);
  EXPECT_FALSE(ParseIntegerText("9223372036854775808", &i));  // beyond long long
  EXPECT_FALSE(ParseIntegerText("1.0", &i));
}

}  // namespace
}  // namespace stewart::spec_detail
