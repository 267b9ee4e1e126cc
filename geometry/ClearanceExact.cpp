// The exact path of the clearance test (see Clearance.h). The only translation unit that
// includes CGAL, so nothing else pays its compile time.
//
// In box coordinates cell (col, row) is the closed square [col, col+1] x [row, row+1]. With
// B = [0, c]^2 and O the obstacle cells (design and holes) inside the box:
//   erosion  E = {p : p + B inside F} = R \ (O (+) [-c, 0]^2), restricted to R = [-c, W] x [-c, H],
//                the lower-left corners of the squares that can touch the box;
//   opening  E (+) B, with CGAL::minkowski_sum_2 per polygon with holes;
//   offending part  (F inside the box) \ opening, regularised (positive area only).
// O (+) [-c, 0]^2 is the union of the obstacle rectangles each grown by c to the west and south,
// which is exactly the Minkowski sum of the union.

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/minkowski_sum_2.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "geometry/Clearance.h"

namespace cairn::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = Kernel::FT;
using Point = Kernel::Point_2;
using Polygon = CGAL::Polygon_2<Kernel>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<Kernel>;
using PolygonSet = CGAL::Polygon_set_2<Kernel>;

Polygon rectangle(const FT& x0, const FT& y0, const FT& x1, const FT& y1) {
  Polygon p;  // counterclockwise, as Polygon_set_2 requires
  p.push_back(Point(x0, y0));
  p.push_back(Point(x1, y0));
  p.push_back(Point(x1, y1));
  p.push_back(Point(x0, y1));
  return p;
}

struct Rect {
  int col0, row0, col1, row1;  // inclusive cell ranges
};

// Covers the sites where mask == value with few rectangles: row runs, merged with the identical
// run of the row below. Fewer input polygons make the aggregated joins much faster.
std::vector<Rect> runRectangles(const FreeSpace& space, std::uint8_t value) {
  std::vector<Rect> done;
  std::map<std::pair<int, int>, int> open;  // run [col0, col1] -> first row
  for (int row = 0; row <= space.height; ++row) {
    std::map<std::pair<int, int>, int> next;
    for (int col = 0; row < space.height && col < space.width;) {
      const auto at = [&](int c) {
        return space.free[static_cast<std::size_t>(row) * space.width + c] == value;
      };
      if (!at(col)) {
        ++col;
        continue;
      }
      int end = col;
      while (end + 1 < space.width && at(end + 1)) ++end;
      const auto it = open.find({col, end});
      next[{col, end}] = it == open.end() ? row : it->second;
      if (it != open.end()) open.erase(it);
      col = end + 1;
    }
    for (const auto& [run, first] : open) done.push_back({run.first, first, run.second, row - 1});
    open = std::move(next);
  }
  return done;
}

// The largest integer k <= v, exactly.
int floorInt(const FT& v) {
  int k = static_cast<int>(std::floor(CGAL::to_double(v)));
  while (FT(k) > v) --k;
  while (FT(k + 1) <= v) ++k;
  return k;
}

}  // namespace

std::vector<std::uint8_t> narrowCellsExact(const FreeSpace& space, double clearance) {
  assert(clearance > 0 && std::isfinite(clearance));
  std::vector<std::uint8_t> narrow(space.free.size(), 0);
  if (space.free.empty()) return narrow;
  // Integer clearances are evaluated at c - 1/2 (see Clearance.h: same cells, and the erosion at
  // c would have zero-width parts that regularised operations drop). A double is an exact
  // dyadic rational, so FT(clearance) is the exact value the caller gave.
  FT c(clearance);
  if (std::floor(clearance) == clearance) c = c - FT(1) / FT(2);
  const FT W(space.width), H(space.height);

  std::vector<Polygon> grown;
  for (const Rect& r : runRectangles(space, 0))
    grown.push_back(rectangle(FT(r.col0) - c, FT(r.row0) - c, FT(r.col1 + 1), FT(r.row1 + 1)));
  PolygonSet obstaclesGrown;
  obstaclesGrown.join(grown.begin(), grown.end());

  PolygonSet erosion(rectangle(-c, -c, W, H));
  erosion.difference(obstaclesGrown);

  std::vector<PolygonWithHoles> erosionParts;
  erosion.polygons_with_holes(std::back_inserter(erosionParts));
  const Polygon square = rectangle(FT(0), FT(0), c, c);
  std::vector<PolygonWithHoles> dilated;
  dilated.reserve(erosionParts.size());
  for (const PolygonWithHoles& part : erosionParts)
    dilated.push_back(CGAL::minkowski_sum_2(part, square));
  PolygonSet opening;
  opening.join(dilated.begin(), dilated.end());

  std::vector<Polygon> freeRects;
  for (const Rect& r : runRectangles(space, 1))
    freeRects.push_back(rectangle(FT(r.col0), FT(r.row0), FT(r.col1 + 1), FT(r.row1 + 1)));
  PolygonSet uncovered;
  uncovered.join(freeRects.begin(), freeRects.end());
  uncovered.difference(opening);

  // Map the uncovered set back to cells without assuming it is a union of cells. Its boundary
  // is axis-parallel (the inputs are, and Minkowski sums with an axis-parallel square keep
  // that). Cut each part into horizontal slabs at its vertices' y and at the integers: inside a
  // slab the part is a union of x-intervals between consecutive crossings of its vertical
  // edges (even-odd over the outer boundary and the holes together, which also holds for the
  // "relatively simple" boundaries with pinch vertices that Polygon_set_2 produces). A cell
  // offends when one of those intervals overlaps it with positive length.
  std::vector<PolygonWithHoles> parts;
  uncovered.polygons_with_holes(std::back_inserter(parts));
  struct VerticalEdge {
    FT x, yLow, yHigh;
  };
  for (const PolygonWithHoles& part : parts) {
    std::vector<VerticalEdge> verticals;
    std::vector<FT> ys;
    const auto collect = [&](const Polygon& p) {
      for (auto e = p.edges_begin(); e != p.edges_end(); ++e) {
        const Point& a = e->source();
        const Point& b = e->target();
        if (a.x() != b.x() && a.y() != b.y())
          throw std::logic_error("narrowCellsExact: uncovered set has a non-axis-parallel edge");
        ys.push_back(a.y());
        if (a.x() == b.x())
          verticals.push_back({a.x(), CGAL::min(a.y(), b.y()), CGAL::max(a.y(), b.y())});
      }
    };
    collect(part.outer_boundary());
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) collect(*h);
    const CGAL::Bbox_2 box = part.outer_boundary().bbox();
    const int row0 = std::max(0, static_cast<int>(std::floor(box.ymin())) - 1);
    const int row1 = std::min(space.height - 1, static_cast<int>(std::ceil(box.ymax())));
    for (int k = row0; k <= row1 + 1; ++k) ys.push_back(FT(k));
    std::sort(ys.begin(), ys.end());
    ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
    std::vector<FT> crossings;
    for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
      // Integers are among the cuts, so the slab lies in one row: the one of its lower end.
      const int row = floorInt(ys[j]);
      if (row < 0 || row >= space.height) continue;
      const FT ym = (ys[j] + ys[j + 1]) / 2;
      crossings.clear();
      for (const VerticalEdge& e : verticals)
        if (e.yLow < ym && ym < e.yHigh) crossings.push_back(e.x);
      std::sort(crossings.begin(), crossings.end());
      for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
        const FT& from = crossings[k];
        const FT& to = crossings[k + 1];
        // Columns col with col < to and col + 1 > from.
        const int col0 = std::max(0, floorInt(from));
        int col1 = floorInt(to);
        if (FT(col1) == to) --col1;
        for (int col = col0; col <= std::min(col1, space.width - 1); ++col) {
          const std::size_t site = static_cast<std::size_t>(row) * space.width + col;
          if (!space.free[site])  // regularised operations keep the result inside F
            throw std::logic_error("narrowCellsExact: uncovered area outside F");
          narrow[site] = 1;
        }
      }
    }
  }
  return narrow;
}

}  // namespace cairn::geometry
