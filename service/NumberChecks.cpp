#include "service/NumberChecks.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <utility>

#include "geometry/InputError.h"

namespace cairn::service {

std::string readableNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string rangeText(double lo, double hi, bool openLow) {
  return std::string(openLow ? "(" : "[") + readableNumber(lo) + ", " + readableNumber(hi) + "]";
}

std::string finiteNumberProblem(const std::string& text, double lo, double hi, bool openLow) {
  const std::string range = rangeText(lo, hi, openLow);
  double v = 0;
  std::size_t used = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    return "expected a number in " + range + ", not '" + text + "'";
  if (!std::isfinite(v)) return "expected a finite number in " + range + ", not '" + text + "'";
  if (v < lo || v > hi || (openLow && v == lo))
    return "expected a number in " + range + ", not " + text;
  return "";
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, ',')) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.push_back("");
  return parts;
}

namespace {

// The digits of `text` as a number, or nothing when they are not all digits; `overflow` when
// they are but the number exceeds 2^64 - 1.
std::optional<std::uint64_t> decimalValue(const std::string& text, bool& overflow) {
  overflow = false;
  if (text.empty()) return std::nullopt;
  std::uint64_t v = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (v > (std::numeric_limits<std::uint64_t>::max() - digit) / 10) overflow = true;
    v = v * 10 + digit;
  }
  return v;
}

// "-12", "+3", "12": a sign followed by digits, which is a number a person meant, outside the
// range when negative; anything else is not a whole number.
bool signedDigits(const std::string& text) {
  const std::size_t from = !text.empty() && (text[0] == '-' || text[0] == '+') ? 1 : 0;
  if (from == text.size()) return false;
  for (std::size_t i = from; i < text.size(); ++i)
    if (text[i] < '0' || text[i] > '9') return false;
  return true;
}

}  // namespace

std::string wholeNumberProblem(const std::string& text, std::uint64_t lo, std::uint64_t hi) {
  const std::string range = std::to_string(lo) + " to " + std::to_string(hi);
  bool overflow = false;
  const auto value = decimalValue(text, overflow);
  if (value && !overflow && *value >= lo && *value <= hi) return "";
  // A negative number, a number that overflows, or one outside the range: the range, and the
  // number as typed.
  if (signedDigits(text) && text.size() <= 64) return "expected " + range + ", not " + text;
  std::string shown = text.size() > 64 ? text.substr(0, 64) + "..." : text;
  for (char& c : shown)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return "expected a whole number from " + range + ", not '" + shown + "'";
}

std::uint64_t parseWholeNumber(const std::string& option, const std::string& text, std::uint64_t lo,
                               std::uint64_t hi) {
  if (const std::string why = wholeNumberProblem(text, lo, hi); !why.empty())
    throw InputError(option, 0, 0, why);
  bool overflow = false;
  return *decimalValue(text, overflow);
}

void checkRange(const std::string& option, long long value, long long lo, long long hi) {
  if (value < lo || value > hi)
    throw InputError(
        option, 0, 0,
        wholeNumberProblem(std::to_string(value), static_cast<std::uint64_t>(std::max(lo, 0LL)),
                           static_cast<std::uint64_t>(std::max(hi, 0LL))));
}

std::uint64_t parseByteSize(const std::string& option, const std::string& text) {
  if (text.empty()) return 0;
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::string unit = text.substr(used);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 0;
  if (unit.empty() || unit == "B") scale = 1;
  for (auto [name, s] : {std::pair{"K", 1024.0},
                         {"M", 1024.0 * 1024},
                         {"G", 1024.0 * 1024 * 1024},
                         {"T", 1024.0 * 1024 * 1024 * 1024}}) {
    const std::string n = name;
    if (unit == n || unit == n + "B" || unit == n + "IB") scale = s;
  }
  if (used == 0 || scale == 0 || !(value > 0) || value * scale > 1.8e19)
    throw InputError(option, 0, 0,
                     "expected a positive size in bytes with an optional K, M, G or T suffix, "
                     "not '" +
                         text + "'");
  return static_cast<std::uint64_t>(value * scale);
}

std::string secondsProblem(const std::string& text, bool positive) {
  return finiteNumberProblem(text, 0, kMaxSeconds, positive);
}

}  // namespace cairn::service
