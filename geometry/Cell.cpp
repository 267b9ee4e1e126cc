#include "geometry/Cell.h"

#include <algorithm>

#include "geometry/EnumNames.h"

namespace cairn::geometry {

namespace {
constexpr EnumNames<Direction, 4> kDirectionNames({"east", "north", "west", "south"});
}  // namespace

std::string_view toString(Direction d) { return kDirectionNames[d]; }

std::optional<Direction> parseDirection(std::string_view s) { return kDirectionNames.parse(s); }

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
