#include "tools/OptionChecks.h"

#include <cmath>
#include <cstdio>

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

CLI::Validator probability() { return finiteNumber(0, 1); }

CLI::Validator seconds(bool positive) { return finiteNumber(0, 365.0 * 24 * 3600, positive); }

}  // namespace cairn::tools
