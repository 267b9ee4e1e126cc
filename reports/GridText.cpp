#include "reports/GridText.h"

#include <algorithm>
#include <sstream>

namespace cairn::reports {

std::string drawGrid(const geometry::Box& box, const std::function<char(geometry::Cell)>& glyph,
                     int margin) {
  if (box.empty()) return "";
  const int x0 = box.minX - margin, x1 = box.maxX + margin;
  const int y0 = box.minY - margin, y1 = box.maxY + margin;
  const int labelWidth =
      static_cast<int>(std::max(std::to_string(y0).size(), std::to_string(y1).size()));
  std::ostringstream out;
  // Column ruler: the x coordinate of every 5th column, written upwards-free on one line.
  std::string ruler(static_cast<std::size_t>(x1 - x0 + 1), ' ');
  for (int x = x0; x <= x1; ++x) {
    if (x % 5 != 0) continue;
    const std::string label = std::to_string(x);
    const std::size_t at = static_cast<std::size_t>(x - x0);
    bool fits = at + label.size() <= ruler.size();
    for (std::size_t k = 0; fits && k < label.size(); ++k) fits = ruler[at + k] == ' ';
    if (fits && (at == 0 || ruler[at - 1] == ' ')) ruler.replace(at, label.size(), label);
  }
  out << std::string(static_cast<std::size_t>(labelWidth) + 1, ' ') << ruler << "\n";
  for (int y = y1; y >= y0; --y) {
    std::string label = std::to_string(y);
    out << std::string(static_cast<std::size_t>(labelWidth) - label.size(), ' ') << label << ' ';
    for (int x = x0; x <= x1; ++x) out << glyph({x, y});
    out << "\n";
  }
  return out.str();
}

char stepGlyph(std::size_t n) {
  static const std::string glyphs =
      "123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLNOPQRSTUVWYZ";
  static_assert(kLastStepGlyph == 59);
  return n >= 1 && n <= glyphs.size() ? glyphs[n - 1] : '*';
}

const char* const kStepGlyphLegend = "1-9, a-z, A-Z (not M, X; * beyond 59)";

}  // namespace cairn::reports
