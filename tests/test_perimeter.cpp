// Perimeter following (geometry/Perimeter.h): exact contours of small sets worked out by hand,
// and the properties the Alg 1 rule set relies on, checked on seeded random polyominoes.

#include <catch2/catch.hpp>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "geometry/Perimeter.h"

using namespace cairn::geometry;

namespace {

constexpr Direction E = Direction::East, N = Direction::North, W = Direction::West,
                    S = Direction::South;

std::vector<Pose> poses(std::initializer_list<std::tuple<int, int, Direction>> list) {
  std::vector<Pose> out;
  for (auto [x, y, d] : list) out.push_back({{x, y}, d});
  return out;
}

// A 4-connected set of `n` cells grown from (0, 0) inside a `box` x `box` window, seeded.
std::vector<Cell> randomPolyomino(unsigned seed, int n, int box) {
  std::mt19937 rng(seed);
  std::set<Cell> cells{{0, 0}};
  std::vector<Cell> list{{0, 0}};
  while (static_cast<int>(list.size()) < n) {
    const Cell from = list[rng() % list.size()];
    const Cell c = neighbour(from, kDirections[rng() % 4]);
    if (c.x < 0 || c.y < 0 || c.x >= box || c.y >= box || cells.count(c)) continue;
    cells.insert(c);
    list.push_back(c);
  }
  return list;
}

// Empty-region labels on the box grown by 2; label 0 is the region touching the border.
std::map<Cell, int> emptyRegions(const std::vector<Cell>& cells) {
  const CellOccupancy occ(cells);
  Box box;
  for (Cell c : cells) box.include(c);
  box = {box.minX - 2, box.minY - 2, box.maxX + 2, box.maxY + 2};
  std::map<Cell, int> label;
  int next = 0;
  for (int y = box.minY; y <= box.maxY; ++y)
    for (int x = box.minX; x <= box.maxX; ++x) {
      const Cell seed{x, y};
      if (occ(seed) || label.count(seed)) continue;
      std::vector<Cell> stack{seed};
      label[seed] = next;
      while (!stack.empty()) {
        const Cell c = stack.back();
        stack.pop_back();
        for (Direction d : kDirections) {
          const Cell m = neighbour(c, d);
          if (!box.contains(m) || occ(m) || label.count(m)) continue;
          label[m] = next;
          stack.push_back(m);
        }
      }
      ++next;
    }
  return label;
}

}  // namespace

TEST_CASE("a single block's contour rounds four outer corners") {
  const std::vector<Cell> block{{0, 0}};
  CHECK(outerContour(block) == poses({{0, -1, E}, {1, 0, N}, {0, 1, W}, {-1, 0, S}}));
  const CellOccupancy occ(block);
  for (const Pose& p : outerContour(block)) CHECK(nextMove(p, occ) == PerimeterMove::RoundCorner);
}

TEST_CASE("the L-tromino's contour turns right once at its inner corner") {
  // Cells (0,0) (1,0) (0,1). From below (0,0) facing east: along the wall to below (1,0), round
  // its corner up to (2,0), round again to (1,1) facing west, where (0,1) is ahead: turn right
  // on the spot, then round (0,1) twice and come down the west side: 8 poses, one per face.
  const std::vector<Cell> l{{0, 0}, {1, 0}, {0, 1}};
  const auto c = outerContour(l);
  CHECK(c == poses({{0, -1, E},
                    {1, -1, E},
                    {2, 0, N},
                    {1, 1, W},
                    {1, 1, N},
                    {0, 2, W},
                    {-1, 1, S},
                    {-1, 0, S}}));
  const CellOccupancy occ(l);
  CHECK(nextMove(c[0], occ) == PerimeterMove::Straight);
  CHECK(nextMove(c[3], occ) == PerimeterMove::TurnRight);
  CHECK(nextMove(c[1], occ) == PerimeterMove::RoundCorner);
  CHECK(toString(c[3]) == "(1, 1) facing west");
}

TEST_CASE("a ring's outer contour never enters the enclosed site") {
  // The 3x3 square without its centre: 12 outer faces; the hole's contour is the centre site
  // with the four headings, turning right at each.
  std::vector<Cell> ring;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x)
      if (x != 1 || y != 1) ring.push_back({x, y});
  const auto outer = outerContour(ring);
  CHECK(outer.size() == 12);
  for (const Pose& p : outer) CHECK(p.site != Cell{1, 1});
  const CellOccupancy occ(ring);
  const auto inner = contour(Pose{{1, 1}, N}, occ);
  CHECK(inner == poses({{1, 1, N}, {1, 1, E}, {1, 1, S}, {1, 1, W}}));
}

TEST_CASE("a diagonal pinch is not crossed") {
  // (0,0) and (1,1) touch at a corner and are joined through (1,0). The empty site (0,1) lies in
  // the outside region; the walker passes it on the way round and never steps diagonally between
  // the two blocks.
  const std::vector<Cell> cells{{0, 0}, {1, 0}, {1, 1}};
  const auto c = outerContour(cells);
  CHECK(c.size() == 8);
  CHECK(c == poses({{0, -1, E},
                    {1, -1, E},
                    {2, 0, N},
                    {2, 1, N},
                    {1, 2, W},
                    {0, 1, S},
                    {0, 1, W},
                    {-1, 0, S}}));
}

TEST_CASE("perimeter following is a bijection on faces and stays in its empty region") {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const auto cells = randomPolyomino(seed, 6 + static_cast<int>(seed % 20), 7);
    const CellOccupancy occ(cells);
    const auto region = emptyRegions(cells);
    std::set<std::tuple<int, int, int>> faces;
    std::size_t outerFaces = 0;
    for (Cell c : cells)
      for (Direction d : kDirections) {
        const Cell e = neighbour(c, d);
        if (occ(e)) continue;
        // The pose on e with c on its left: left(heading) = opposite(d).
        const Pose p{e, rightOf(opposite(d))};
        REQUIRE(isPerimeterPose(p, occ));
        faces.insert({p.site.x, p.site.y, static_cast<int>(p.heading)});
        outerFaces += region.at(e) == 0;
      }
    std::set<std::tuple<int, int, int>> images;
    for (const auto& [x, y, h] : faces) {
      const Pose p{{x, y}, static_cast<Direction>(h)};
      const Pose q = nextPose(p, occ);
      INFO("seed " << seed << " at " << toString(p));
      REQUIRE(isPerimeterPose(q, occ));
      CHECK(region.at(q.site) == region.at(p.site));
      images.insert({q.site.x, q.site.y, static_cast<int>(q.heading)});
    }
    CHECK(images == faces);
    const auto outer = outerContour(cells);
    CHECK(outer.size() == outerFaces);
    for (const Pose& p : outer) CHECK(region.at(p.site) == 0);
  }
}
