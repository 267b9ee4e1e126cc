#pragma once
// Drawing a region of the lattice as monospace text, north at the top, with marker-relative
// coordinates along the edges so a person can find the cells a message names.

#include <functional>
#include <string>

#include "geometry/Cell.h"

namespace cairn::reports {

// Draws every site of `box` grown by `margin` on each side, one character per site from
// `glyph`. The first line labels columns (x, every 5th, and the marker column 0); each row is
// prefixed with its y.
std::string drawGrid(const geometry::Box& box, const std::function<char(geometry::Cell)>& glyph,
                     int margin = 1);

}  // namespace cairn::reports
