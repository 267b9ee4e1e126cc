#pragma once
// Drawing a region of the lattice as monospace text, north at the top, with marker-relative
// coordinates along the edges so a person can find the cells a message names.

#include <cstddef>
#include <functional>
#include <string>

#include "geometry/Cell.h"

namespace cairn::reports {

// Draws every site of `box` grown by `margin` on each side, one character per site from
// `glyph`. The first line labels columns (x, every 5th, and the marker column 0); each row is
// prefixed with its y.
std::string drawGrid(const geometry::Box& box, const std::function<char(geometry::Cell)>& glyph,
                     int margin = 1);

// The glyph of step (or round) n >= 1 in a grid, shared by verify and plan so that one legend
// reads both: 1-9, a-z, then A-Z without M and X (the marker and the misplaced block), '*'
// beyond kLastStepGlyph.
char stepGlyph(std::size_t n);
inline constexpr std::size_t kLastStepGlyph = 59;
// "1-9, a-z, A-Z (not M, X; * beyond 59)", for the legends under those grids.
extern const char* const kStepGlyphLegend;

}  // namespace cairn::reports
