#include "geometry/Cell.h"

#include <algorithm>

namespace cairn::geometry {

std::string_view toString(Direction d) {
  switch (d) {
    case Direction::East: return "east";
    case Direction::North: return "north";
    case Direction::West: return "west";
    case Direction::South: return "south";
  }
  return "?";
}

std::optional<Direction> parseDirection(std::string_view s) {
  for (Direction d : kDirections)
    if (toString(d) == s) return d;
  return std::nullopt;
}

std::string toString(Cell c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

void Box::include(Cell c) {
  if (empty()) {
    *this = {c.x, c.y, c.x, c.y};
    return;
  }
  minX = std::min(minX, c.x);
  minY = std::min(minY, c.y);
  maxX = std::max(maxX, c.x);
  maxY = std::max(maxY, c.y);
}

}  // namespace cairn::geometry
