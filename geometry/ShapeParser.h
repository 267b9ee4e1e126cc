#pragma once
// Reading the `.shape` format of SPEC §1. Every deviation from the format throws InputError
// naming file, line and column; nothing is guessed.
//
// Decisions where SPEC §1 is silent (also in README, "Shape format"):
// - a header value may be followed by a trailing comment: whitespace, then ';';
// - comment lines may stand anywhere, also between and after grid lines; blank lines may follow
//   the grid, but a grid line after a blank one is an error (a blank line inside the grid);
// - trailing spaces on a grid line, tabs and every other character are errors;
// - columns are counted in characters (UTF-8 code points), from 1.

#include <cstdint>
#include <string>
#include <string_view>

#include "geometry/ShapeMap.h"

namespace cairn::geometry {

// Limits on input, documented in the README: larger inputs are refused with an InputError.
inline constexpr std::uintmax_t kMaxShapeFileBytes = 64ull << 20;
inline constexpr int kMaxGridLines = 5000;
inline constexpr int kMaxGridColumns = 5000;
inline constexpr double kMaxRobotWidth = 1e6;

// \param fileName used only in error messages.
ShapeMap parseShape(std::string_view text, const std::string& fileName);

// Reads and parses one file; a missing file, a directory or an oversized file is an InputError
// with line 0 (the whole file).
ShapeMap readShapeFile(const std::string& path);

// The whole-line comments of a shape file, without the leading ';' and surrounding blanks.
// Tests read `; expect: ...` from here.
std::vector<std::string> readShapeComments(std::string_view text);

}  // namespace cairn::geometry
