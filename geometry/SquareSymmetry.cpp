#include "geometry/SquareSymmetry.h"

#include <algorithm>

#include "geometry/ShapeMap.h"

namespace cairn::geometry {

std::string_view toString(Symmetry s) {
  static constexpr std::array<std::string_view, 8> names = {
      "identity",         "rotate 90",          "rotate 180",          "rotate 270",
      "reflect x -> -x", "reflect, rotate 90", "reflect, rotate 180", "reflect, rotate 270"};
  return names[s.index()];
}

std::vector<Cell> normalized(std::vector<Cell> cells) {
  if (cells.empty()) return cells;
  int minX = cells.front().x, minY = cells.front().y;
  for (Cell c : cells) minX = std::min(minX, c.x), minY = std::min(minY, c.y);
  for (Cell& c : cells) c = {c.x - minX, c.y - minY};
  std::sort(cells.begin(), cells.end(), rowMajorLess);
  return cells;
}

std::vector<Cell> transformed(const std::vector<Cell>& cells, Symmetry s) {
  std::vector<Cell> out;
  out.reserve(cells.size());
  for (Cell c : cells) out.push_back(s.apply(c));
  return normalized(std::move(out));
}

std::vector<Symmetry> stabilizer(const std::vector<Cell>& cells) {
  const std::vector<Cell> self = normalized(cells);
  std::vector<Symmetry> group;
  for (Symmetry s : kSymmetries)
    if (transformed(self, s) == self) group.push_back(s);
  return group;
}

}  // namespace cairn::geometry
