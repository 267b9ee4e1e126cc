// Design validation (SPEC §2, geometry/Validation.h): every problem kind on small hand-made
// designs, with exact cells and message text, and a generated 1000 x 1000 design.

#include <algorithm>
#include <catch2/catch.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/ShapeParser.h"
#include "geometry/Validation.h"

using namespace cairn::geometry;

namespace Catch {
template <>
struct StringMaker<Cell> {
  static std::string convert(Cell c) { return toString(c); }
};
}  // namespace Catch

namespace {

ValidationReport check(const std::string& text, ValidationOptions options = {}) {
  return validate(parseShape(text, "t.shape"), options);
}

ValidationOptions forAlgorithm(Algorithm a) {
  ValidationOptions o;
  o.algorithm = a;
  return o;
}

std::vector<std::string> kinds(const std::vector<Problem>& problems) {
  std::vector<std::string> out;
  for (const Problem& p : problems) out.push_back(p.kind);
  return out;
}

using Cells = std::vector<Cell>;

}  // namespace

TEST_CASE("a design with no cells is empty, and nothing else is checked") {
  const ValidationReport r = validate(ShapeMap{}, forAlgorithm(Algorithm::A1A));
  CHECK_FALSE(r.valid);
  CHECK(r.cells == 0);
  REQUIRE(r.problems.size() == 1);
  CHECK(r.problems[0].kind == "empty");
  CHECK(r.problems[0].cells.empty());
  CHECK(r.problems[0].message == "the design has no cells: draw at least the marker 'M'");
  CHECK(r.warnings.empty());
}

TEST_CASE("a single cell and an L are valid") {
  for (const char* text : {"M\n", "#\n#\nM##\n", "M##\n#\n#\n"}) {
    const ValidationReport r = check(text);
    INFO(text);
    CHECK(r.valid);
    CHECK(r.problems.empty());
    CHECK(r.warnings.empty());
    CHECK(r.clearanceMethod == ClearanceMethod::Grid);
  }
  CHECK(check("#\n#\nM##\n").cells == 5);
}

TEST_CASE("a diagonal gap does not connect: it closes a hole") {
  const ValidationReport r = check(".##\n#.#\n##M\n");
  CHECK_FALSE(r.valid);
  REQUIRE(r.problems.size() == 1);
  CHECK(r.problems[0].kind == "hole");
  CHECK(r.problems[0].cells == Cells{{-1, 1}});
  CHECK(r.problems[0].message ==
        "a hole of 1 cell at x=-1..-1, y=1..1 would be enclosed; robots cannot reach it and the "
        "structure must be solid: fill it or open it to the outside");
}

TEST_CASE("one problem per hole, with all its cells") {
  const ValidationReport r = check(
      "######\n"
      "#..#.#\n"
      "#.####\n"
      "M#####\n");
  REQUIRE(kinds(r.problems) == std::vector<std::string>{"hole", "hole"});
  CHECK(r.problems[0].cells == Cells{{1, 1}, {1, 2}, {2, 2}});
  CHECK(r.problems[0].message ==
        "a hole of 3 cells at x=1..2, y=1..2 would be enclosed; robots cannot reach it and the "
        "structure must be solid: fill it or open it to the outside");
  CHECK(r.problems[1].cells == Cells{{4, 2}});
  CHECK(r.problems[1].message ==
        "a hole of 1 cell at x=4..4, y=2..2 would be enclosed; robots cannot reach it and the "
        "structure must be solid: fill it or open it to the outside");
}

TEST_CASE("pieces touching only at a corner are disconnected") {
  const ValidationReport r = check(".#\nM.\n");
  REQUIRE(kinds(r.problems) == std::vector<std::string>{"disconnected"});
  CHECK(r.problems[0].cells == Cells{{1, 1}});
  CHECK(r.problems[0].message ==
        "the design falls apart into 2 pieces that share no edge: the marker's piece has 1 cell "
        "at x=0..0, y=0..0; the other has 1 cell at x=1..1, y=1..1; join every piece to the "
        "marker's through cells that share an edge (touching at a corner does not connect)");
}

TEST_CASE("disconnected names the pieces, largest first, and counts the rest") {
  SECTION("three pieces") {
    const ValidationReport r = check(
        "##...#\n"
        "......\n"
        "..M...\n");
    REQUIRE(kinds(r.problems) == std::vector<std::string>{"disconnected"});
    CHECK(r.problems[0].cells == Cells{{-2, 2}, {-1, 2}, {3, 2}});
    CHECK(r.problems[0].message ==
          "the design falls apart into 3 pieces that share no edge: the marker's piece has 1 "
          "cell at x=0..0, y=0..0; the others have 2 cells at x=-2..-1, y=2..2, 1 cell at "
          "x=3..3, y=2..2; join every piece to the marker's through cells that share an edge "
          "(touching at a corner does not connect)");
  }
  SECTION("eight pieces: five named") {
    const ValidationReport r = check("M..#..#..#..#..#..#..#\n");
    REQUIRE(kinds(r.problems) == std::vector<std::string>{"disconnected"});
    CHECK(r.problems[0].cells.size() == 7);
    CHECK(r.problems[0].message ==
          "the design falls apart into 8 pieces that share no edge: the marker's piece has 1 "
          "cell at x=0..0, y=0..0; the others have 1 cell at x=3..3, y=0..0, 1 cell at x=6..6, "
          "y=0..0, 1 cell at x=9..9, y=0..0, 1 cell at x=12..12, y=0..0, 1 cell at x=15..15, "
          "y=0..0 and 2 more pieces of 2 cells in all; join every piece to the marker's through "
          "cells that share an edge (touching at a corner does not connect)");
  }
}

TEST_CASE("notches for robot width 1 (c = 2)") {
  SECTION("1 wide fails") {
    const ValidationReport r = check("#.##\n####\nM###\n");
    REQUIRE(kinds(r.problems) == std::vector<std::string>{"narrow-concavity"});
    CHECK(r.problems[0].cells == Cells{{1, 2}});
    CHECK(r.problems[0].narrowestWidth == 1);
    CHECK(r.problems[0].message ==
          "the notch at x=1..1, y=2..2 is 1 block wide; two robots of width 1 need 2: widen it to "
          "at least 2 blocks or fill it");
  }
  SECTION("1 wide and 3 deep fails with all its cells") {
    const ValidationReport r = check("#.##\n#.##\n#.##\nM###\n");
    REQUIRE(kinds(r.problems) == std::vector<std::string>{"narrow-concavity"});
    CHECK(r.problems[0].cells == Cells{{1, 1}, {1, 2}, {1, 3}});
    CHECK(r.problems[0].message ==
          "the notch at x=1..1, y=1..3 is 1 block wide; two robots of width 1 need 2: widen it to "
          "at least 2 blocks or fill it");
  }
  SECTION("2 wide passes") {
    CHECK(check("#..#\n####\nM###\n").valid);
    CHECK(check("#..#\n#..#\n#..#\nM###\n").valid);
  }
  SECTION("a U with a 1-wide gap fails, with a 2-wide gap passes") {
    const ValidationReport r = check("#.#\n#.#\nM##\n");
    REQUIRE(kinds(r.problems) == std::vector<std::string>{"narrow-concavity"});
    CHECK(r.problems[0].cells == Cells{{1, 1}, {1, 2}});
    CHECK(check("#..#\n#..#\nM###\n").valid);
  }
  SECTION("two notches are two problems, south to north") {
    const ValidationReport r = check(
        "##.###\n"
        "######\n"
        "M###.#\n");
    REQUIRE(kinds(r.problems) == std::vector<std::string>{"narrow-concavity", "narrow-concavity"});
    CHECK(r.problems[0].cells == Cells{{4, 0}});
    CHECK(r.problems[1].cells == Cells{{2, 2}});
  }
}

TEST_CASE("robot width 1.5 (c = 3): a 2-wide notch fails, a 3-wide one passes") {
  const std::string two = "robot-width = 1.5\n#..#\n#..#\n####\nM###\n";
  const ValidationReport r = check(two);
  CHECK(r.robotWidth == 1.5);
  CHECK(r.clearance == 3);
  CHECK(r.clearanceMethod == ClearanceMethod::Grid);
  REQUIRE(kinds(r.problems) == std::vector<std::string>{"narrow-concavity"});
  CHECK(r.problems[0].cells == Cells{{1, 2}, {2, 2}, {1, 3}, {2, 3}});
  CHECK(r.problems[0].narrowestWidth == 2);
  CHECK(r.problems[0].message ==
        "the notch at x=1..2, y=2..3 is 2 blocks wide; two robots of width 1.5 need 3: widen it "
        "to at least 3 blocks or fill it");
  CHECK(check("robot-width = 1.5\n#...#\n#...#\n#####\nM####\n").valid);
  SECTION("the option overrides the header") {
    ValidationOptions o;
    o.robotWidth = 1;
    CHECK(check(two, o).valid);
  }
}

TEST_CASE("robot width 0.75 (c = 1.5) goes the exact way: 1 wide fails, 2 wide passes") {
  ValidationOptions o;
  o.robotWidth = 0.75;
  const ValidationReport r = check("#.##\n#.##\nM###\n", o);
  CHECK(r.clearanceMethod == ClearanceMethod::Exact);
  REQUIRE(kinds(r.problems) == std::vector<std::string>{"narrow-concavity"});
  CHECK(r.problems[0].cells == Cells{{1, 1}, {1, 2}});
  CHECK(r.problems[0].message ==
        "the notch at x=1..1, y=1..2 is 1 block wide; two robots of width 0.75 need 1.5: widen it "
        "to at least 2 blocks or fill it");
  const ValidationReport ok = check("#..#\n#..#\nM###\n", o);
  CHECK(ok.valid);
  CHECK(ok.clearanceMethod == ClearanceMethod::Exact);
  SECTION("forcing either path gives the same problems") {
    for (ClearanceMethod m : {ClearanceMethod::Grid, ClearanceMethod::Exact}) {
      o.clearance = m;
      const ValidationReport forced = check("#.##\n#.##\nM###\n", o);
      CHECK(forced.clearanceMethod == m);
      REQUIRE(forced.problems.size() == 1);
      CHECK(forced.problems[0].cells == r.problems[0].cells);
      CHECK(forced.problems[0].message == r.problems[0].message);
    }
  }
}

TEST_CASE("Auto takes the grid path for a non-integer clearance on a large box") {
  // 201 x 201 sites, over kExactAutoMaxSites (100 x 100), with a 1-wide notch at the north edge.
  std::vector<Cell> cells;
  for (int y = 0; y <= 200; ++y)
    for (int x = 0; x <= 200; ++x)
      if (!(x == 100 && y >= 198)) cells.push_back({x, y});
  ValidationOptions o;
  o.robotWidth = 0.75;
  const ValidationReport r = validate(ShapeMap(cells), o);
  CHECK(r.clearanceMethod == ClearanceMethod::Grid);
  REQUIRE(kinds(r.problems) == std::vector<std::string>{"narrow-concavity"});
  CHECK(r.problems[0].cells == Cells{{100, 198}, {100, 199}, {100, 200}});
}

TEST_CASE("a hole is reported only as hole, never also as a narrow concavity") {
  const ValidationReport r = check("###\n#.#\nM##\n");
  REQUIRE(kinds(r.problems) == std::vector<std::string>{"hole"});
}

TEST_CASE("marker-edge for Alg 1A") {
  const ValidationOptions a1a = forAlgorithm(Algorithm::A1A);
  SECTION("the named face is on the boundary: passes") {
    CHECK(check("marker-edge = west\nM#\n", a1a).valid);
    CHECK(check("marker-edge = north\nM#\n", a1a).valid);
  }
  SECTION("a design cell beyond the named face: fails") {
    const ValidationReport r = check("marker-edge = east\nM#\n", a1a);
    REQUIRE(kinds(r.problems) == std::vector<std::string>{"marker-edge"});
    CHECK(r.problems[0].cells == Cells{{0, 0}, {1, 0}});
    CHECK(r.problems[0].message ==
          "the marker's distinct edge faces east, but (1, 0) beyond it is a design cell, so the "
          "edge ends up inside the structure and robots running Alg 1A never meet it: name "
          "another face in marker-edge or move the marker (faces on the boundary here: north, "
          "west, south)");
  }
  SECTION("no marker-edge header: fails, since Alg 1A needs one") {
    const ValidationReport r = check("M#\n", a1a);
    REQUIRE(kinds(r.problems) == std::vector<std::string>{"marker-edge"});
    CHECK(r.problems[0].cells == Cells{{0, 0}});
    CHECK(r.problems[0].message ==
          "Alg 1A starts every robot at the marker's distinct edge, but the design names none: "
          "add a header line `marker-edge = <north|south|east|west>` naming a face with no "
          "design cell beyond it (faces on the boundary here: north, west, south)");
  }
  SECTION("a marker enclosed on all sides") {
    const ValidationReport r = check("marker-edge = north\n###\n#M#\n###\n", a1a);
    REQUIRE(kinds(r.problems) == std::vector<std::string>{"marker-edge"});
    CHECK(r.problems[0].cells == Cells{{0, 0}, {0, 1}});
    CHECK(r.problems[0].message ==
          "the marker's distinct edge faces north, but (0, 1) beyond it is a design cell, so the "
          "edge ends up inside the structure and robots running Alg 1A never meet it: name "
          "another face in marker-edge or move the marker (no face of the marker is on the "
          "boundary, so move the marker to a boundary cell)");
  }
  SECTION("other algorithms and no algorithm do not check the marker edge") {
    for (Algorithm a : {Algorithm::A1B, Algorithm::A1C, Algorithm::A2})
      CHECK(check("marker-edge = east\nM#\n", forAlgorithm(a)).valid);
    CHECK(check("marker-edge = east\nM#\n").valid);
    CHECK(check("M#\n").valid);
  }
}

TEST_CASE("marker-interior is a warning for Alg 1B") {
  const ValidationOptions a1b = forAlgorithm(Algorithm::A1B);
  const std::string message =
      "the marker at (0, 0) has no face on the boundary of the design (beyond each face is a "
      "design cell or an enclosed hole); robots running Alg 1B may find no known label on the "
      "perimeter and get lost, though construction still completes: move the marker to a "
      "boundary cell";
  SECTION("an interior marker warns, and the design stays valid") {
    const ValidationReport r = check("###\n#M#\n###\n", a1b);
    CHECK(r.valid);
    CHECK(r.problems.empty());
    REQUIRE(kinds(r.warnings) == std::vector<std::string>{"marker-interior"});
    CHECK(r.warnings[0].cells == Cells{{0, 0}});
    CHECK(r.warnings[0].message == message);
  }
  SECTION("a face toward a hole is not on the boundary") {
    const ValidationReport r = check("####\n#M.#\n####\n", a1b);
    CHECK(kinds(r.problems) == std::vector<std::string>{"hole"});
    REQUIRE(kinds(r.warnings) == std::vector<std::string>{"marker-interior"});
    CHECK(r.warnings[0].message == message);
  }
  SECTION("a marker on the boundary, or another algorithm: no warning") {
    CHECK(check("###\n#M.\n###\n", a1b).warnings.empty());
    CHECK(check("###\nM##\n###\n", a1b).warnings.empty());
    CHECK(check("###\n#M#\n###\n", forAlgorithm(Algorithm::A1C)).warnings.empty());
    CHECK(check("###\n#M#\n###\n").warnings.empty());
  }
}

TEST_CASE("every problem is reported, in kind order") {
  const ValidationReport r = check(
      "marker-edge = east\n"
      "#.##..#\n"
      "####...\n"
      "#.##...\n"
      "M###..#\n",
      forAlgorithm(Algorithm::A1A));
  CHECK(kinds(r.problems) ==
        std::vector<std::string>{"disconnected", "hole", "narrow-concavity", "marker-edge"});
  CHECK(r.problems[0].cells == Cells{{6, 0}, {6, 3}});
  CHECK(r.problems[1].cells == Cells{{1, 1}});
  CHECK(r.problems[2].cells == Cells{{1, 3}});
}

TEST_CASE("a robot width that is not positive is refused") {
  ValidationOptions o;
  o.robotWidth = 0;
  CHECK_THROWS_WITH(check("M\n", o),
                    "robot width must be a positive number of block widths, not 0");
  o.robotWidth = -2.5;
  CHECK_THROWS_WITH(check("M\n", o),
                    "robot width must be a positive number of block widths, not -2.5");
}

TEST_CASE("a generated 1000 x 1000 design with holes and notches") {
  constexpr int kSide = 1000;
  std::vector<std::uint8_t> solid(static_cast<std::size_t>(kSide) * kSide, 1);
  const auto clear = [&](int x, int y) { solid[static_cast<std::size_t>(y) * kSide + x] = 0; };
  std::vector<std::size_t> holeSizes, notchSizes;
  // 20 rectangular holes of 1 x 1 up to 4 x 3, well apart and inside.
  for (int i = 0; i < 20; ++i) {
    const int w = 1 + i % 4, h = 1 + i % 3;
    for (int dx = 0; dx < w; ++dx)
      for (int dy = 0; dy < h; ++dy) clear(50 + 45 * i + dx, 500 + dy);
    holeSizes.push_back(static_cast<std::size_t>(w) * h);
  }
  // 10 notches 1 wide and 3 deep from the south edge, 15 of depth 1..15 from the north edge.
  for (int i = 0; i < 10; ++i) {
    for (int dy = 0; dy < 3; ++dy) clear(500 + 20 * i, dy);
    notchSizes.push_back(3);
  }
  for (int i = 0; i < 15; ++i)
    for (int d = 0; d <= i; ++d) clear(30 + 60 * i, kSide - 1 - d);
  // Problems come in row-major order of their first cell: the deepest north notch first.
  for (int i = 14; i >= 0; --i) notchSizes.push_back(static_cast<std::size_t>(i) + 1);
  // 10 notches 2 wide and 5 deep from the east edge, and a wide bay: both fine for c = 2.
  for (int i = 0; i < 10; ++i)
    for (int dx = 0; dx < 5; ++dx)
      for (int dy = 0; dy < 2; ++dy) clear(kSide - 1 - dx, 100 + 80 * i + dy);
  for (int x = 0; x < 30; ++x)
    for (int y = 300; y < 340; ++y) clear(x, y);
  std::vector<Cell> cells;
  cells.reserve(solid.size());
  for (int y = 0; y < kSide; ++y)
    for (int x = 0; x < kSide; ++x)
      if (solid[static_cast<std::size_t>(y) * kSide + x]) cells.push_back({x, y});
  const ShapeMap shape(cells);

  const ValidationReport r = validate(shape);
  CHECK(r.cells == cells.size());
  CHECK_FALSE(r.valid);
  std::vector<std::size_t> holes, notches;
  for (const Problem& p : r.problems) {
    if (p.kind == "hole")
      holes.push_back(p.cells.size());
    else if (p.kind == "narrow-concavity")
      notches.push_back(p.cells.size());
    else
      FAIL("unexpected problem " << p.kind << ": " << p.message);
  }
  // Holes come in row-major order of their first cell, i.e. west to east here.
  CHECK(holes == holeSizes);
  CHECK(notches == notchSizes);
  REQUIRE(r.problems.size() == 45);
  CHECK(r.problems[20].message ==
        "the notch at x=500..500, y=0..2 is 1 block wide; two robots of width 1 need 2: widen it "
        "to at least 2 blocks or fill it");
  CHECK(r.problems[30].message ==
        "the notch at x=870..870, y=985..999 is 1 block wide; two robots of width 1 need 2: "
        "widen it to at least 2 blocks or fill it");
  CHECK(r.problems[44].message ==
        "the notch at x=30..30, y=999..999 is 1 block wide; two robots of width 1 need 2: widen "
        "it to at least 2 blocks or fill it");
}
