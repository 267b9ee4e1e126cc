#include "geometry/ShapeWriter.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace cairn::geometry {

std::string writeShape(const ShapeMap& shape) {
  std::ostringstream out;
  // The parser reads whitespace and ';' after the '=' as a trailing comment, so a name that
  // starts with ';' (read from "name =;x") is written against the '=' to read back the same.
  if (!shape.name().empty())
    out << (shape.name().front() == ';' ? "name =" : "name = ") << shape.name() << "\n";
  if (shape.markerEdge()) out << "marker-edge = " << toString(*shape.markerEdge()) << "\n";
  if (shape.robotWidth() != 1.0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", shape.robotWidth());
    out << "robot-width = " << buf << "\n";
  }
  const Box& b = shape.bounds();
  for (int y = b.maxY; y >= b.minY; --y) {
    std::string row;
    for (int x = b.minX; x <= b.maxX; ++x) {
      const Cell c{x, y};
      row += c == Cell{0, 0} && shape.contains(c) ? 'M' : shape.contains(c) ? '#' : '.';
    }
    // Trailing empties are implicit, but a row must keep one '.': a blank line would end the grid.
    row.erase(std::max<std::size_t>(1, row.find_last_not_of('.') + 1));
    out << row << "\n";
  }
  return out.str();
}

}  // namespace cairn::geometry
