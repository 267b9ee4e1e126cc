#include "geometry/Perimeter.h"

#include <algorithm>

#include "geometry/ShapeMap.h"

namespace cairn::geometry {

std::vector<Pose> outerContour(const std::vector<Cell>& cells) {
  if (cells.empty()) return {};
  const Cell lowest = *std::min_element(cells.begin(), cells.end(), rowMajorLess);
  return contour(outerPoseBelow(lowest), CellOccupancy(cells));
}

std::string_view toString(PerimeterMove m) {
  switch (m) {
    case PerimeterMove::TurnRight:
      return "turn right";
    case PerimeterMove::Straight:
      return "straight";
    case PerimeterMove::RoundCorner:
      return "round corner";
  }
  return "?";
}

std::string toString(Pose p) {
  return toString(p.site) + " facing " + std::string(toString(p.heading));
}

}  // namespace cairn::geometry
