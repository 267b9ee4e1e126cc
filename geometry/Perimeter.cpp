#include "geometry/Perimeter.h"

#include <algorithm>

#include "geometry/EnumNames.h"
#include "geometry/ShapeMap.h"

namespace cairn::geometry {

std::vector<Pose> outerContour(const std::vector<Cell>& cells) {
  if (cells.empty()) return {};
  const Cell lowest = *std::min_element(cells.begin(), cells.end(), rowMajorLess);
  return contour(outerPoseBelow(lowest), CellOccupancy(cells));
}

std::string_view toString(PerimeterMove m) {
  static constexpr EnumNames<PerimeterMove, 3> kNames({"turn right", "straight", "round corner"});
  return kNames[m];
}

std::string toString(Pose p) {
  return toString(p.site) + " facing " + std::string(toString(p.heading));
}

}  // namespace cairn::geometry
