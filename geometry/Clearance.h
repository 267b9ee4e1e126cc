#pragma once
// The concavity clearance test of SPEC §2 (`narrow-concavity`): two robots of width w pass each
// other only where the outer free space F contains the c x c square, c = 2w, around every point.
//
// F is the union of the closed empty unit cells 4-connected through empty cells to the outside of
// the design's bounding box, plus everything outside the box (holes are not part of F). A point
// of F is covered when some axis-aligned c x c square inside F contains it; F passes when it
// equals its morphological opening by that square, i.e. every point is covered. A cell of F
// offends when a part of it of positive area is not covered.
//
// Two implementations that must agree (tests/test_clearance.cpp compares them on random designs):
// - the grid path (ClearanceGrid.cpp): a cell of F is covered iff it lies in some c x c window of
//   cells of F (sites outside the box count as cells of F), decided with separable sliding
//   windows in time and memory linear in the box;
// - the exact path (ClearanceExact.cpp, the only translation unit that includes CGAL): builds F
//   inside the box as a polygon set over an exact rational kernel, erodes it by the square (the
//   complement of the obstacles dilated by the reflected square), dilates the result with
//   CGAL::minkowski_sum_2, and maps the positive-area difference between F and that opening
//   back to the cells it touches.
//
// Lemma (why the narrowest width is a whole number and why the grid path serves every c):
// let w(C), the local width of a cell C of F, be the largest integer k such that C lies in a
// k x k window of cells of F (w(C) >= 1: C itself is such a window). A square of side s > k
// inside F that overlaps C with positive area meets at least k + 1 consecutive columns and rows
// of cells, all of F, among them C, so C lies in a (k + 1) x (k + 1) window: hence no square of
// side greater than w(C) touches the inside of C, while the w(C) x w(C) window is itself covered
// by squares of every side s <= w(C). Every cell is therefore covered completely or not at all,
// and it offends exactly when w(C) < c, i.e. when w(C) < ceil(c). Consequences used below:
// - the grid path with window side ceil(c) is exact for every real c > 0;
// - a region's narrowest width (the largest s such that every point of the region lies in some
//   s x s square inside F) is min over its cells of w(C), an integer below c.
// The exact path does not rely on the lemma for non-integer c. For integer c it evaluates the
// opening at c - 1/2 (same offending cells by the lemma) because regularised Boolean operations
// drop the zero-width parts of the erosion that squares fitting exactly (a corridor exactly c
// wide) produce; for non-integer c the erosion has no such parts, as its vertical edges lie at
// x in Z (right) or Z - c (left), which never meet (likewise for y).

#include <cstdint>
#include <span>
#include <vector>

namespace cairn::geometry {

// F restricted to the design's bounding box, as a dense row-major mask in box coordinates:
// site = row * width + col, col 0 the westmost column, row 0 the southmost row.
struct FreeSpace {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> free;  // 1 where the site is a cell of F; design and hole cells are 0
};

// Both return a mask over the box: 1 for the cells of F that offend for clearance c.
// \pre clearance > 0 and finite; space.free.size() == width * height.
// The grid path uses window side ceil(c) (exact for every c by the lemma above).
std::vector<std::uint8_t> narrowCellsGrid(const FreeSpace& space, double clearance);
// Exact and much slower (on this machine up to about 0.4 s for a 50 x 50 box full of notches,
// 2 s for 100 x 100); meant for small designs whose clearance is not an integer, and as the
// reference for the grid path.
std::vector<std::uint8_t> narrowCellsExact(const FreeSpace& space, double clearance);

// The sites of a width x height grid that lie in some side x side window containing no blocked
// site; sites outside the grid count as unblocked. Blocked sites are never covered.
// O(width * height) time and memory whatever `side` (a window larger than the grid behaves like
// one a site larger than the grid). \pre side >= 1
std::vector<std::uint8_t> coveredBySquares(const std::vector<std::uint8_t>& blocked, int width,
                                           int height, std::int64_t side);

// The narrowest width of an offending region (see the lemma): the largest integer s <= ceil(c)-1
// such that every site of `region` lies in an s x s window of F. Binary search over s, each probe
// a coveredBySquares() on the region's bounding box grown by s - 1.
// \pre region non-empty, its sites are cells of F that offend for clearance c
int narrowestWidth(const FreeSpace& space, std::span<const std::int32_t> region, double clearance);

}  // namespace cairn::geometry
