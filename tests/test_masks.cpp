// DesignMasks' Euler characteristic and the trapped check it shortens, against a reference that
// knows nothing of the masks: a breadth-first search on the cells of the plane around the design.

#include <catch2/catch.hpp>
#include <cstddef>
#include <deque>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "geometry/ShapeMap.h"
#include "geometry/ShapeParser.h"
#include "tests/RandomDesign.h"
#include "tests/ShapeLibrary.h"
#include "verifier/DesignMasks.h"

using cairn::geometry::Cell;
using cairn::geometry::ShapeMap;
using namespace cairn::verifier;

namespace {

// The cells of p and the empty cells around them on the design's bounding box grown by one cell
// each side (so that its edge is all outside p and joined to the outside of the design's box).
struct Reference {
  int chi = 0;            // 8-connected pieces of p less bounded 4-connected regions outside p
  bool trapped = false;   // a design cell outside p has no 4-connected path outside p off the box
};

Reference reference(const ShapeMap& design, const std::set<Cell>& p) {
  const cairn::geometry::Box box = design.bounds();
  const int x0 = box.minX - 1, y0 = box.minY - 1, x1 = box.maxX + 1, y1 = box.maxY + 1;
  const auto inside = [&](Cell c) { return c.x >= x0 && c.x <= x1 && c.y >= y0 && c.y <= y1; };
  std::map<Cell, int> label;
  auto flood = [&](Cell start, int id, bool inP, bool eight) {
    std::deque<Cell> queue{start};
    label[start] = id;
    bool edge = false;
    while (!queue.empty()) {
      const Cell c = queue.front();
      queue.pop_front();
      if (c.x == x0 || c.x == x1 || c.y == y0 || c.y == y1) edge = true;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy) {
          if ((dx == 0 && dy == 0) || (!eight && dx != 0 && dy != 0)) continue;
          const Cell n{c.x + dx, c.y + dy};
          if (!inside(n) || label.count(n) || (p.count(n) != 0) != inP) continue;
          label[n] = id;
          queue.push_back(n);
        }
    }
    return edge;
  };
  Reference r;
  int id = 0;
  for (const Cell c : p)
    if (!label.count(c)) {
      flood(c, id++, true, true);
      ++r.chi;
    }
  std::set<int> bounded;
  for (int x = x0; x <= x1; ++x)
    for (int y = y0; y <= y1; ++y) {
      const Cell c{x, y};
      if (p.count(c) || label.count(c)) continue;
      const int mine = id++;
      if (!flood(c, mine, false, false)) {
        --r.chi;
        bounded.insert(mine);
      }
    }
  for (const Cell c : design.cells())
    if (!p.count(c) && bounded.count(label.at(c))) r.trapped = true;
  return r;
}

template <std::size_t K>
CellBits<K> bitsOf(const ShapeMap& design, const std::set<Cell>& p) {
  CellBits<K> b;
  for (const Cell c : p) b.set(static_cast<std::size_t>(design.indexOf(c)));
  return b;
}

// Checks one structure at width K; `connected` says whether p is 4-connected (the shortcut's
// precondition). Returns whether p encloses a region (the characteristic is not 1).
template <std::size_t K>
bool checkOne(const ShapeMap& design, const DesignMasks& m, const std::set<Cell>& p,
              bool connected) {
  const Reference want = reference(design, p);
  const CellBits<K> bits = bitsOf<K>(design, p);
  const Neighbours<K> n = m.neighbours(bits);
  INFO("design " << design.size() << " cells, |p| = " << p.size() << ", words " << K);
  REQUIRE(m.eulerCharacteristic(bits, n) == want.chi);
  REQUIRE(m.unreachable(bits).any() == want.trapped);
  if (connected) REQUIRE(m.anyUnreachableConnected(bits, n) == want.trapped);
  return want.chi != 1;
}

// Over the 4-connected structures checked: how many enclose a region, how many trap a site.
struct Tally {
  int enclosing = 0, trapped = 0, checked = 0;
};

// Random growth from the marker (every prefix 4-connected, as the explorer's structures) and
// random subsets of the design (any shape, for the characteristic alone), at the design's own
// width and at the widest.
void checkDesign(const ShapeMap& design, std::mt19937& rng, Tally& tally, int runs) {
  const DesignMasks m(design);
  const auto& cells = design.cells();
  auto one = [&](const std::set<Cell>& p, bool connected) {
    switch (m.words()) {
      case 1: checkOne<1>(design, m, p, connected); break;
      case 2: checkOne<2>(design, m, p, connected); break;
      case 3: checkOne<3>(design, m, p, connected); break;
      case 4: checkOne<4>(design, m, p, connected); break;
      default: break;
    }
    const bool enclosing = checkOne<kMaxWords>(design, m, p, connected);
    if (!connected) return;
    tally.enclosing += enclosing;
    tally.trapped += reference(design, p).trapped;
    ++tally.checked;
  };
  for (int run = 0; run < runs; ++run) {
    std::set<Cell> p{cells[m.markerIndex()]};
    one(p, true);
    while (p.size() < cells.size()) {
      std::vector<Cell> frontier;
      for (const Cell c : p)
        for (auto d : cairn::geometry::kDirections)
          if (design.contains(neighbour(c, d)) && !p.count(neighbour(c, d)))
            frontier.push_back(neighbour(c, d));
      if (frontier.empty()) break;  // the marker's piece of a design in several pieces
      p.insert(frontier[std::uniform_int_distribution<std::size_t>(0, frontier.size() - 1)(rng)]);
      one(p, true);
    }
    const double density = std::uniform_real_distribution<double>(0.2, 0.9)(rng);
    std::set<Cell> subset;
    for (const Cell c : cells)
      if (std::bernoulli_distribution(density)(rng)) subset.insert(c);
    one(subset, false);
  }
}

}  // namespace

TEST_CASE("masks: the Euler characteristic and the trapped shortcut agree with a plain search") {
  std::mt19937 rng(20261224);
  Tally tally;
  SECTION("random designs of one to four words: holes, ragged rows, inner corners") {
    for (int n : {6, 12, 20, 35, 49, 64, 65, 90, 130, 200})
      for (int design = 0; design < 6; ++design)
        checkDesign(cairn::test::randomDesign(rng, n), rng, tally, 3);
  }
  SECTION("the shape library: frames, rooms, gaps, checkerboards, designs in pieces") {
    for (const std::string& f : cairn::test::shapeFiles("shapes")) {
      ShapeMap design;
      try {
        design = cairn::geometry::readShapeFile(f);
      } catch (const std::exception&) {
        continue;  // not a design the explorer takes
      }
      if (design.empty() || design.size() > kMaxVerifierCells || design.indexOf({0, 0}) < 0)
        continue;
      INFO(f);
      checkDesign(design, rng, tally, design.size() <= 64 ? 4 : 1);
    }
  }
  // The structures above include enough enclosing and trapping ones to tell the shortcut from
  // one that always or never floods, and some that enclose only cells of a design hole.
  CHECK(tally.enclosing > 50);
  CHECK(tally.trapped > 20);
  CHECK(tally.trapped < tally.enclosing);
  CHECK(tally.checked > 1000);
}

TEST_CASE("masks: corner-sharing cells count as touching, across cells outside the design") {
  // The two cells of a design that meet only at a corner are one piece; a ring round a one-cell
  // design hole, with a spur that gives the outline inner corners, encloses one region.
  const ShapeMap pair = cairn::geometry::parseShape(
      "#.\n"
      ".M\n",
      "pair.shape");
  const DesignMasks m(pair);
  CellBits<1> both = m.all<1>();
  CHECK(m.eulerCharacteristic(both, m.neighbours(both)) == 1);
  const ShapeMap ring = cairn::geometry::parseShape(
      "###.\n"
      "#.##\n"
      "#M#.\n"
      "###.\n",
      "ring.shape");
  const DesignMasks r(ring);
  CellBits<1> all = r.all<1>();
  CHECK(r.eulerCharacteristic(all, r.neighbours(all)) == 0);  // one piece around the hole
  CHECK_FALSE(r.anyUnreachableConnected(all, r.neighbours(all)));  // the hole is no site
}

TEST_CASE("masks: one-word designs with one group per direction agree with the group loop") {
  // Such designs (every rectangle among them) read each vertical and diagonal neighbour mask
  // with one shift; at two words the same design goes through the loop over groups, whose
  // results (and the characteristic from them) must be the same, for any p.
  std::mt19937 rng(20261225);
  std::vector<ShapeMap> designs;
  for (int w = 1; w <= 16; ++w)
    for (int h = 1; w * h <= 64; ++h) {
      std::vector<Cell> cells;
      for (int x = 0; x < w; ++x)
        for (int y = 0; y < h; ++y) cells.push_back({x, y});
      const ShapeMap box(cells);
      designs.push_back(box.withMarkerAt(
          box.cells()[std::uniform_int_distribution<std::size_t>(0, box.size() - 1)(rng)]));
    }
  for (int n : {5, 20, 40, 64})
    for (int design = 0; design < 10; ++design)
      designs.push_back(cairn::test::randomDesign(rng, n));  // holes, ragged rows: more groups
  int compared = 0;
  for (const ShapeMap& design : designs) {
    const DesignMasks m(design);
    REQUIRE(m.words() == 1);
    for (int run = 0; run < 40; ++run) {
      const double density = std::uniform_real_distribution<double>(0.1, 0.9)(rng);
      std::set<Cell> p;
      for (const Cell c : design.cells())
        if (std::bernoulli_distribution(density)(rng)) p.insert(c);
      const CellBits<1> one = bitsOf<1>(design, p);
      const CellBits<2> two = bitsOf<2>(design, p);
      const Neighbours<1> n1 = m.neighbours(one);
      const Neighbours<2> n2 = m.neighbours(two);
      INFO("design " << design.size() << " cells in a box of " << design.bounds().width()
                     << " x " << design.bounds().height() << ", |p| = " << p.size());
      REQUIRE(n1.north.w[0] == n2.north.w[0]);
      REQUIRE(n1.south.w[0] == n2.south.w[0]);
      REQUIRE(n1.east.w[0] == n2.east.w[0]);
      REQUIRE(n1.west.w[0] == n2.west.w[0]);
      REQUIRE(m.eulerCharacteristic(one, n1) == m.eulerCharacteristic(two, n2));
      REQUIRE(m.eulerCharacteristic(one, n1) == reference(design, p).chi);
      ++compared;
    }
  }
  CHECK(compared > 5000);
}

TEST_CASE("masks: the trapped pre-test lets every structure that traps a site through") {
  // mayTrap() may say yes for a structure that traps nothing, never no for one that traps a
  // site: any p, connected or not, on designs with holes and without. On hole-free designs it
  // must also say no often, or it would be no pre-test.
  std::mt19937 rng(20261226);
  std::vector<ShapeMap> designs;
  for (int w = 1; w <= 9; ++w)
    for (int h = 1; h <= 7; ++h) {
      std::vector<Cell> cells;
      for (int x = 0; x < w; ++x)
        for (int y = 0; y < h; ++y) cells.push_back({x, y});
      const ShapeMap box(cells);
      designs.push_back(box.withMarkerAt(box.cells()[0]));
    }
  for (int n : {8, 20, 40, 64, 100, 200})
    for (int design = 0; design < 12; ++design)
      designs.push_back(cairn::test::randomDesign(rng, n));
  int trapping = 0, trappingInHoled = 0, refused = 0, holeFree = 0;
  for (const ShapeMap& design : designs) {
    const DesignMasks m(design);
    // A design hole is a bounded region outside the design: p = the whole design shows it.
    std::set<Cell> whole(design.cells().begin(), design.cells().end());
    const bool holes = reference(design, whole).chi != 1;  // the design is one piece
    for (int run = 0; run < 60; ++run) {
      const double density = std::uniform_real_distribution<double>(0.2, 0.95)(rng);
      std::set<Cell> p;
      for (const Cell c : design.cells())
        if (std::bernoulli_distribution(density)(rng)) p.insert(c);
      const CellBits<kMaxWords> bits = bitsOf<kMaxWords>(design, p);
      const bool trapped = reference(design, p).trapped;
      const bool may = m.mayTrap(bits, m.neighbours(bits));
      INFO("design " << design.size() << " cells, |p| = " << p.size() << ", holes " << holes);
      REQUIRE(m.unreachable(bits).any() == trapped);
      if (trapped) REQUIRE(may);
      if (m.words() == 1) {
        const CellBits<1> one = bitsOf<1>(design, p);
        REQUIRE(m.mayTrap(one, m.neighbours(one)) == may);
      }
      trapping += trapped;
      trappingInHoled += trapped && holes;
      if (!holes) {
        ++holeFree;
        refused += !may;
      }
    }
  }
  CHECK(trapping > 200);
  CHECK(trappingInHoled > 20);
  CHECK(refused > holeFree / 4);
}
