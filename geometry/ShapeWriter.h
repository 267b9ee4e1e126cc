#pragma once
// Writing the `.shape` format: parseShape(writeShape(s)) == s for every ShapeMap s with a marker.

#include <string>

#include "geometry/ShapeMap.h"

namespace cairn::geometry {

std::string writeShape(const ShapeMap& shape);

}  // namespace cairn::geometry
