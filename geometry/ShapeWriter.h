#pragma once
// Writing the `.shape` format: parseShape(writeShape(s)) == s for every ShapeMap s with a marker.

#include <string>

#include "geometry/ShapeMap.h"

namespace cairn::geometry {

std::string writeShape(const ShapeMap& shape);

// Writes to a temporary file beside `path` and renames it into place, so a reader never sees a
// half-written file. Throws InputError when the directory cannot be written.
void writeShapeFile(const ShapeMap& shape, const std::string& path);

}  // namespace cairn::geometry
