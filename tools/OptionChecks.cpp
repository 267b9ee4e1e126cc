#include "tools/OptionChecks.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "geometry/InputError.h"

namespace cairn::tools {

std::string readableNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

CLI::Validator finiteNumber(double lo, double hi, bool openLow) {
  const std::string range =
      std::string(openLow ? "(" : "[") + readableNumber(lo) + ", " + readableNumber(hi) + "]";
  return CLI::Validator(
      [lo, hi, openLow, range](std::string& text) -> std::string {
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
      },
      "NUMBER in " + range);
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, ',')) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.push_back("");
  return parts;
}

void checkRange(const std::string& option, long long value, long long lo, long long hi) {
  if (value < lo || value > hi)
    throw InputError(option, 0, 0,
                     "expected " + std::to_string(lo) + " to " + std::to_string(hi) + ", not " +
                         std::to_string(value));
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

CLI::Validator probability() { return finiteNumber(0, 1); }

CLI::Validator seconds(bool positive) { return finiteNumber(0, 365.0 * 24 * 3600, positive); }

}  // namespace cairn::tools
