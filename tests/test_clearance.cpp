// The clearance test of SPEC §2 on its own (geometry/Clearance.h): the grid path against brute
// force, the exact CGAL path against the grid path on seeded random designs, narrowest widths.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "geometry/Clearance.h"
#include "geometry/Connectivity.h"

using namespace cairn::geometry;

namespace {

// A picture in box coordinates, top line northmost: '.' a cell of F, anything else blocked.
FreeSpace picture(const std::vector<std::string>& rows) {
  FreeSpace s;
  s.height = static_cast<int>(rows.size());
  s.width = static_cast<int>(rows.front().size());
  s.free.resize(static_cast<std::size_t>(s.width) * s.height);
  for (int r = 0; r < s.height; ++r)
    for (int c = 0; c < s.width; ++c)
      s.free[static_cast<std::size_t>(r) * s.width + c] = rows[s.height - 1 - r][c] == '.';
  return s;
}

// The mask drawn the same way: '.' blocked or not in F, 'o' free but not flagged, 'X' flagged.
std::vector<std::string> draw(const FreeSpace& s, const std::vector<std::uint8_t>& mask) {
  std::vector<std::string> rows(s.height, std::string(s.width, '#'));
  for (int r = 0; r < s.height; ++r)
    for (int c = 0; c < s.width; ++c) {
      const std::size_t site = static_cast<std::size_t>(r) * s.width + c;
      if (s.free[site]) rows[s.height - 1 - r][c] = mask[site] ? 'X' : '.';
    }
  return rows;
}

bool freeAt(const FreeSpace& s, int c, int r) {
  if (c < 0 || r < 0 || c >= s.width || r >= s.height) return true;
  return s.free[static_cast<std::size_t>(r) * s.width + c] != 0;
}

// Brute force: does some k x k window containing (c, r) hold only cells of F?
bool inFreeWindow(const FreeSpace& s, int c, int r, int k) {
  for (int x0 = c - k + 1; x0 <= c; ++x0)
    for (int y0 = r - k + 1; y0 <= r; ++y0) {
      bool ok = true;
      for (int x = x0; ok && x < x0 + k; ++x)
        for (int y = y0; ok && y < y0 + k; ++y) ok = freeAt(s, x, y);
      if (ok) return true;
    }
  return false;
}

// A random design on a w x h box and its outer free space: empty components touching the
// border of the box are F, the others (holes) are not.
FreeSpace randomFreeSpace(std::mt19937& rng, int w, int h) {
  std::uniform_real_distribution<double> u(0, 1);
  const double density = 0.35 + 0.4 * u(rng);
  std::vector<std::uint8_t> empty(static_cast<std::size_t>(w) * h);
  for (auto& e : empty) e = u(rng) >= density;
  FreeSpace s{w, h, std::vector<std::uint8_t>(empty.size(), 0)};
  const GridComponents parts(empty, w, h);
  for (int k = 0; k < parts.count(); ++k)
    if (parts.touchesBorder(k))
      for (const std::int32_t site : parts.sites(k)) s.free[site] = 1;
  return s;
}

std::size_t countSet(const std::vector<std::uint8_t>& m) {
  return static_cast<std::size_t>(std::count(m.begin(), m.end(), 1));
}

}  // namespace

TEST_CASE("coveredBySquares matches a brute-force window scan, windows larger than the grid too") {
  std::mt19937 rng(20240611);
  int checked = 0;
  for (int round = 0; round < 300; ++round) {
    const int w = 1 + static_cast<int>(rng() % 7), h = 1 + static_cast<int>(rng() % 7);
    const FreeSpace s = randomFreeSpace(rng, w, h);
    std::vector<std::uint8_t> blocked(s.free.size());
    for (std::size_t i = 0; i < blocked.size(); ++i) blocked[i] = !s.free[i];
    const int side = 1 + static_cast<int>(rng() % 10);  // up to beyond w + 1 and h + 1
    const std::vector<std::uint8_t> covered = coveredBySquares(blocked, w, h, side);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        const bool expected = freeAt(s, c, r) && inFreeWindow(s, c, r, side);
        INFO("round " << round << " side " << side << " site " << c << "," << r);
        REQUIRE(static_cast<bool>(covered[static_cast<std::size_t>(r) * w + c]) == expected);
        ++checked;
      }
  }
  CHECK(checked > 3000);
}

TEST_CASE("a window side beyond the grid behaves like one a site larger than the grid") {
  // A 3 x 2 grid, all blocked but the middle column: that column is free, and a window of any
  // side >= 4 can reach it only when it clips to the column alone, which it cannot in x.
  const FreeSpace s = picture({"#.#", "#.#"});
  std::vector<std::uint8_t> blocked(s.free.size());
  for (std::size_t i = 0; i < blocked.size(); ++i) blocked[i] = !s.free[i];
  for (std::int64_t side : {2LL, 4LL, 1000000LL})
    CHECK(countSet(coveredBySquares(blocked, 3, 2, side)) == 0);
  CHECK(countSet(coveredBySquares(blocked, 3, 2, 1)) == 2);
}

TEST_CASE("a 1-wide notch offends for c = 2 on both paths, a 2-wide one does not") {
  const FreeSpace one = picture({"#.##", "####", "####"});
  const std::vector<std::string> oneFlagged = {"#X##", "####", "####"};
  CHECK(draw(one, narrowCellsGrid(one, 2)) == oneFlagged);
  CHECK(draw(one, narrowCellsExact(one, 2)) == oneFlagged);
  const FreeSpace two = picture({"#..#", "####", "####"});
  CHECK(countSet(narrowCellsGrid(two, 2)) == 0);
  CHECK(countSet(narrowCellsExact(two, 2)) == 0);
}

TEST_CASE("non-integer clearances on the exact path") {
  const FreeSpace one = picture({"#.##", "#.##", "####"});
  const FreeSpace two = picture({"#..#", "#..#", "####"});
  const FreeSpace three = picture({"#...#", "#...#", "#####"});
  SECTION("robot width 0.75, c = 1.5: a 1-wide notch fails, a 2-wide one passes") {
    CHECK(draw(one, narrowCellsExact(one, 1.5)) ==
          std::vector<std::string>{"#X##", "#X##", "####"});
    CHECK(countSet(narrowCellsExact(two, 1.5)) == 0);
  }
  SECTION("c = 0.5 and c = 1: nothing fails, each cell of F is a square of side 1") {
    CHECK(countSet(narrowCellsExact(one, 0.5)) == 0);
    CHECK(countSet(narrowCellsExact(one, 1)) == 0);
    CHECK(countSet(narrowCellsGrid(one, 1)) == 0);
  }
  SECTION("c = 2.5: the 2-wide notch fails, the 3-wide passes") {
    CHECK(countSet(narrowCellsExact(two, 2.5)) == 4);
    CHECK(countSet(narrowCellsExact(three, 2.5)) == 0);
    CHECK(countSet(narrowCellsExact(three, 3)) == 0);
    CHECK(countSet(narrowCellsExact(three, 3.25)) == 6);
  }
  SECTION("c just above an integer") {
    CHECK(countSet(narrowCellsExact(two, 2.0001)) == 4);
    CHECK(countSet(narrowCellsExact(two, 1.9999)) == 0);
  }
}

TEST_CASE("an inner corner of an L passes, a bay closed off by a diagonal step does not") {
  const FreeSpace l = picture({"#...", "#...", "####"});
  CHECK(countSet(narrowCellsGrid(l, 2)) == 0);
  CHECK(countSet(narrowCellsExact(l, 2)) == 0);
  // A free cell boxed in on three sides and diagonally on the fourth: every 2 x 2 window
  // containing it holds a blocked cell.
  const FreeSpace pinch = picture({"#.#.", "#..#", "####"});
  const std::vector<std::string> expected = {"#X#.", "#XX#", "####"};
  CHECK(draw(pinch, narrowCellsGrid(pinch, 2)) == expected);
  CHECK(draw(pinch, narrowCellsExact(pinch, 2)) == expected);
}

TEST_CASE("grid and exact paths flag the same cells on 240 random designs, c = 1, 2, 3") {
  std::mt19937 rng(7);
  std::size_t flagged = 0, designsWithFlags = 0;
  for (int design = 0; design < 240; ++design) {
    const int w = 3 + static_cast<int>(rng() % 12), h = 3 + static_cast<int>(rng() % 12);
    const FreeSpace s = randomFreeSpace(rng, w, h);
    const double c = 1 + design % 3;
    const std::vector<std::uint8_t> grid = narrowCellsGrid(s, c);
    const std::vector<std::uint8_t> exact = narrowCellsExact(s, c);
    INFO("design " << design << ", c = " << c);
    REQUIRE(draw(s, exact) == draw(s, grid));
    flagged += countSet(grid);
    designsWithFlags += countSet(grid) > 0;
  }
  // The comparison means something only if many designs do have narrow cells.
  CHECK(designsWithFlags > 100);
  CHECK(flagged > 1000);
}

TEST_CASE("exact path at non-integer c flags the cells the grid path flags at ceil(c)") {
  // The lemma of Clearance.h, checked with CGAL where its erosion is exact without it.
  std::mt19937 rng(11);
  const double clearances[] = {0.75, 1.5, 1.25, 2.5, 2.75, 3.5};
  std::size_t flagged = 0;
  for (int design = 0; design < 120; ++design) {
    const int w = 3 + static_cast<int>(rng() % 10), h = 3 + static_cast<int>(rng() % 10);
    const FreeSpace s = randomFreeSpace(rng, w, h);
    const double c = clearances[design % 6];
    const std::vector<std::uint8_t> exact = narrowCellsExact(s, c);
    INFO("design " << design << ", c = " << c);
    REQUIRE(draw(s, exact) == draw(s, narrowCellsGrid(s, c)));
    flagged += countSet(exact);
  }
  CHECK(flagged > 500);
}

TEST_CASE("narrowest width of a region") {
  const auto regionOf = [](const FreeSpace& s, double c) {
    const std::vector<std::uint8_t> narrow = narrowCellsGrid(s, c);
    const GridComponents parts(narrow, s.width, s.height);
    REQUIRE(parts.count() == 1);
    return std::vector<std::int32_t>(parts.sites(0).begin(), parts.sites(0).end());
  };
  SECTION("a 2-wide notch with c = 3 is 2 wide") {
    const FreeSpace s = picture({"#..#", "#..#", "####"});
    CHECK(narrowestWidth(s, regionOf(s, 3), 3) == 2);
  }
  SECTION("a 2-wide bay behind a 1-wide mouth is 1 wide at its narrowest") {
    const FreeSpace s = picture({"##.###", "#...##", "#...##", "######"});
    CHECK(regionOf(s, 3).size() == 7);
    CHECK(narrowestWidth(s, regionOf(s, 3), 3) == 1);
  }
  SECTION("a 3-wide corridor with c = 5 (and c = 4.5) is 3 wide") {
    const FreeSpace s = picture({"#...#", "#...#", "#...#", "#...#", "#####"});
    CHECK(narrowestWidth(s, regionOf(s, 5), 5) == 3);
    CHECK(narrowestWidth(s, regionOf(s, 4.5), 4.5) == 3);
  }
}

TEST_CASE("narrowest widths match brute-force local widths on random designs") {
  std::mt19937 rng(3);
  int regions = 0;
  for (int design = 0; design < 150; ++design) {
    const int w = 3 + static_cast<int>(rng() % 9), h = 3 + static_cast<int>(rng() % 9);
    const FreeSpace s = randomFreeSpace(rng, w, h);
    const double c = 2 + design % 5;
    const std::vector<std::uint8_t> narrow = narrowCellsGrid(s, c);
    const GridComponents parts(narrow, w, h);
    for (int k = 0; k < parts.count(); ++k) {
      int expected = 1 << 20;
      for (const std::int32_t site : parts.sites(k)) {
        int local = 1;
        while (inFreeWindow(s, site % w, site / w, local + 1)) ++local;
        expected = std::min(expected, local);
      }
      INFO("design " << design << " region " << k << " c = " << c);
      REQUIRE(narrowestWidth(s, parts.sites(k), c) == expected);
      ++regions;
    }
  }
  CHECK(regions > 300);
}
