// Alg 1 (lines 5–13) as a step function (verifier/Alg1Step.h) and the `alg1` rule set built on it:
// single decisions worked out by hand, hand-counted state spaces, the 1A/1B relations the brief
// states, and the union shortcut of 1B/1C checked against running a robot from every start.

#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <random>
#include <set>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/Perimeter.h"
#include "geometry/Polyominoes.h"
#include "geometry/ShapeParser.h"
#include "verifier/Alg1Step.h"
#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"
#include "verifier/Explorer.h"
#include "verifier/ModelVerification.h"
#include "verifier/SiteKernel.h"
#include "verifier/StructureModel.h"
#include "verifier/rules/Alg1.h"
#include "tests/RandomDesign.h"
#include "tests/ShapeLibrary.h"

using namespace cairn;
using namespace cairn::verifier;
using geometry::Cell;
using geometry::Direction;
using geometry::Pose;

namespace {

constexpr Direction E = Direction::East, N = Direction::North, W = Direction::West,
                    S = Direction::South;

geometry::ShapeMap shape(const std::string& text) { return geometry::parseShape(text, "test"); }

std::vector<Word> structureOf(const geometry::ShapeMap& design, const std::vector<Cell>& cells) {
  std::vector<Word> p(wordsFor(design.size()));
  for (Cell c : cells) {
    const int i = design.indexOf(c);
    REQUIRE(i >= 0);
    CellSetRef{p}.set(static_cast<std::size_t>(i));
  }
  return p;
}

std::set<Cell> attachableCells(const geometry::ShapeMap& design, const RuleSet& rules,
                               const std::vector<Word>& p) {
  std::vector<Word> out(p.size());
  rules.attachable(CellSetView{p}, {}, CellSetRef{out});
  std::set<Cell> cells;
  for (std::size_t i = 0; i < design.size(); ++i)
    if (CellSetView{out}.test(i)) cells.insert(design.cells()[i]);
  return cells;
}

// The design sites beside `blocks` that P (their cell set) does not hold, once per block beside
// each (so a random pick favours sites with more blocks around, as a growing structure does).
std::vector<Cell> openSites(const geometry::ShapeMap& design, const std::vector<Cell>& blocks,
                            const std::vector<Word>& p) {
  std::vector<Cell> open;
  for (Cell b : blocks)
    for (Direction d : geometry::kDirections) {
      const Cell c = geometry::neighbour(b, d);
      const int i = design.indexOf(c);
      if (i >= 0 && !CellSetView{p}.test(static_cast<std::size_t>(i))) open.push_back(c);
    }
  return open;
}

Verification verify(const geometry::ShapeMap& design, std::string_view variant) {
  const auto rules = alg1RuleSet().make(design, variant);
  return explore(design, *rules, "alg1", SearchOptions{});
}

// Every 4-connected P ⊆ S containing the marker. \pre design.size() <= 16
std::vector<std::vector<Word>> connectedStructures(const geometry::ShapeMap& design) {
  const std::size_t n = design.size(), marker = static_cast<std::size_t>(design.indexOf({0, 0}));
  std::vector<std::vector<Word>> out;
  for (std::uint32_t mask = 0; mask < (1u << n); ++mask) {
    if (!(mask >> marker & 1u)) continue;
    std::uint32_t seen = 1u << marker, frontier = seen;
    while (frontier) {
      std::uint32_t next = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (frontier >> i & 1u)
          for (Direction d : geometry::kDirections) {
            const int j = design.indexOf(geometry::neighbour(design.cells()[i], d));
            if (j >= 0 && (mask >> j & 1u) && !(seen >> j & 1u)) next |= 1u << j;
          }
      seen |= next;
      frontier = next;
    }
    if (seen == mask) out.push_back({Word{mask}});
  }
  return out;
}

// A w x h rectangle with each cell kept with probability `keep` (the south-west corner always,
// so that it is never empty), the marker on one of its cells at random: the knocked-out cells
// make holes and ragged rows, so that structures enclosing empty sites are reached.
geometry::ShapeMap knockedOutBox(std::mt19937& rng, int w, int h, double keep) {
  std::bernoulli_distribution in(keep);
  std::vector<Cell> cells;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if ((x == 0 && y == 0) || in(rng)) cells.push_back({x, y});
  const geometry::ShapeMap s(cells);
  return s.withMarkerAt(s.cells()[rng() % s.size()]);
}

}  // namespace

TEST_CASE("alg1Step: the decisions of lines 7–13 at single poses") {
  // The 2 x 2 square, blocks at m = (0,0) and (1,0).
  const auto design = shape("##\nM#\n");
  const auto p = structureOf(design, {{0, 0}, {1, 0}});
  const DesignWorld world{design, CellSetView{p}};
  // Along the wall above (1,0) towards (0,1): a design site, but not at an inner corner and not
  // at the end of the row ((0,1) ahead is in the design, (0,0) ahead-left holds a block).
  auto s = alg1Step(Alg1Robot{{{1, 1}, W}, false}, world);
  CHECK_FALSE(s.attach);
  CHECK(s.next == Alg1Robot{{{0, 1}, W}, false});
  // At (0,1) the robot is about to round the marker's corner: end of row. Without having seen a
  // row start it notes one and moves on; having seen one it attaches.
  s = alg1Step(Alg1Robot{{{0, 1}, W}, false}, world);
  CHECK_FALSE(s.attach);
  CHECK(s.next == Alg1Robot{{{-1, 0}, S}, true});
  CHECK(alg1Step(Alg1Robot{{{0, 1}, W}, true}, world).attach);
  // Not a design site: never attaches, even at an end of row with the flag set.
  s = alg1Step(Alg1Robot{{{0, -1}, E}, true}, world);
  CHECK_FALSE(s.attach);
  CHECK(s.next == Alg1Robot{{{1, -1}, E}, true});
  // An inner corner (a block just ahead) on a design site: attach, whatever the flag.
  const auto q = structureOf(design, {{0, 0}, {1, 0}, {0, 1}});
  const DesignWorld corner{design, CellSetView{q}};
  CHECK(alg1Step(Alg1Robot{{{1, 1}, W}, false}, corner).attach);
  CHECK(toString(Alg1Robot{{{0, 1}, W}, true}) == "(0, 1) facing west, seen-row-start");
}

TEST_CASE("runAlg1: a robot that finds no site stops when its state repeats") {
  // The 3 x 3 square with only its centre empty: the outer contour has 12 poses and no design
  // site. From below the marker facing east, the first pose is already an end of row ((1,-1)
  // ahead is not in the design), so the flag is set on the first move; 12 moves later the robot
  // is back at ((1,-1), east) with the flag set: 13 moves, no site.
  const auto design = shape("marker-edge = south\n###\n###\nM##\n");
  std::vector<Cell> ring;
  for (Cell c : design.cells())
    if (c != Cell{1, 1}) ring.push_back(c);
  const auto p = structureOf(design, ring);
  const DesignWorld world{design, CellSetView{p}};
  const Alg1Run run = runAlg1(Alg1Robot{{{0, -1}, E}, false}, world);
  CHECK_FALSE(run.attachedAt);
  CHECK(run.steps == 13);
  for (const char* variant : {"1A", "1B"}) {
    INFO("variant " << variant);
    CHECK(attachableCells(design, *alg1RuleSet().make(design, variant), p).empty());
  }
}

TEST_CASE("alg1: exact state counts on the 2 x 2 square") {
  const auto design = shape("marker-edge = south\n##\nM#\n");
  SECTION("1A: a single chain") {
    // The robot starts below the marker facing east. {m}: the start is an end of row (it is
    // about to round the marker's corner), so it notes a row start and attaches at the next end
    // of row that is a design site, (1,0). {m,(1,0)}: along the wall under (1,0) to (1,-1), whose
    // ahead site is not in the design (row start seen), round up to (2,0) and (1,1) -- not ends
    // of row -- and attach at (0,1), where it would round the marker. {m,(1,0),(0,1)}: at (1,1)
    // facing west, (0,1) is just ahead: attach. 4 states, 3 transitions.
    const auto rules = alg1RuleSet().make(design, "1A");
    std::vector<Cell> built{{0, 0}};
    for (Cell expected : {Cell{1, 0}, Cell{0, 1}, Cell{1, 1}}) {
      const auto sites = attachableCells(design, *rules, structureOf(design, built));
      CHECK(sites == std::set<Cell>{expected});
      built.push_back(expected);
    }
    const auto v = verify(design, "1A");
    CHECK(v.verdict == Verdict::Correct);
    CHECK(v.stats.states == 4);
    CHECK(v.stats.transitions == 3);
  }
  SECTION("1B: starts anywhere on the perimeter") {
    // {m}: all four poses round a corner (ends of row); a robot attaches at the first design
    // site after its start, (1,0) or (0,1). {m,(1,0)}: the only design site that is an end of
    // row or inner corner is (0,1) facing west: -> (0,1). {m,(0,1)}: (1,0) facing north has
    // (1,1) ahead in the design and a wall on its left, not an end of row; (1,1) facing north
    // is about to round (0,1): -> (1,1) only. {m,(1,0),(0,1)} and {m,(0,1),(1,1)}: the last
    // site is an inner corner. States {m}, {m,a}, {m,b}, {m,a,b}, {m,b,c}, S = 6; transitions
    // 2 + 1 + 1 + 1 + 1 = 6.
    const auto rules = alg1RuleSet().make(design, "1B");
    CHECK(attachableCells(design, *rules, structureOf(design, {{0, 0}, {0, 1}})) ==
          std::set<Cell>{{1, 1}});
    const auto v = verify(design, "1B");
    CHECK(v.verdict == Verdict::Correct);
    CHECK(v.stats.states == 6);
    CHECK(v.stats.transitions == 6);
  }
}

TEST_CASE("alg1 1A on a 2 x 3 rectangle has exactly one successor per state") {
  // Every marker, with every marker-edge that faces out of the design.
  const std::string grid[2] = {"###", "###"};
  for (int my = 0; my < 2; ++my)
    for (int mx = 0; mx < 3; ++mx)
      for (Direction edge : geometry::kDirections) {
        const Cell beyond = geometry::neighbour({mx, my}, edge);
        if (beyond.x >= 0 && beyond.x < 3 && beyond.y >= 0 && beyond.y < 2) continue;
        std::string text = "marker-edge = " + std::string(geometry::toString(edge)) + "\n";
        for (int y = 1; y >= 0; --y) {
          std::string line = grid[y];
          if (y == my) line[static_cast<std::size_t>(mx)] = 'M';
          text += line + "\n";
        }
        INFO(text);
        const auto design = shape(text);
        const auto rules = alg1RuleSet().make(design, "1A");
        std::vector<Cell> built{{0, 0}};
        while (built.size() < design.size()) {
          const auto sites = attachableCells(design, *rules, structureOf(design, built));
          REQUIRE(sites.size() == 1);
          built.push_back(*sites.begin());
        }
        const auto v = verify(design, "1A");
        CHECK(v.verdict == Verdict::Correct);
        CHECK(v.stats.states == 6);
        CHECK(v.stats.transitions == 5);
      }
}

TEST_CASE("alg1: 1B and 1C agree and contain 1A's site, on every connected structure") {
  for (const char* text : {"marker-edge = south\n###\nM##\n", "marker-edge = west\n###\nM##\n###\n",
                           "marker-edge = north\nM####\n#####\n.###.\n"}) {
    INFO(text);
    const auto design = shape(text);
    const auto a = alg1RuleSet().make(design, "1A");
    const auto b = alg1RuleSet().make(design, "1B");
    const auto c = alg1RuleSet().make(design, "1C");
    std::size_t checked = 0;
    for (const auto& p : connectedStructures(design)) {
      const auto sa = attachableCells(design, *a, p), sb = attachableCells(design, *b, p);
      CHECK(sb == attachableCells(design, *c, p));
      CHECK(std::includes(sb.begin(), sb.end(), sa.begin(), sa.end()));
      CHECK(sa.size() <= 1);
      ++checked;
    }
    CHECK(checked > 10);
  }
}

TEST_CASE("alg1 1B: the one-pass union equals running a robot from every perimeter pose") {
  // The rule set finds the union in two rounds of the contour; here each start is run on its
  // own with runAlg1, on every connected structure of a square and of Fig. 5's gap design.
  for (const char* text : {"###\n#M#\n###\n", "M####\n#####\n.###.\n"}) {
    INFO(text);
    const auto design = shape(text);
    const auto rules = alg1RuleSet().make(design, "1B");
    for (const auto& p : connectedStructures(design)) {
      const DesignWorld world{design, CellSetView{p}};
      std::vector<Cell> blocks;
      for (std::size_t i = 0; i < design.size(); ++i)
        if (CellSetView{p}.test(i)) blocks.push_back(design.cells()[i]);
      std::set<Cell> expected;
      for (const Pose& start : geometry::outerContour(blocks))
        if (auto at = runAlg1(Alg1Robot{start, false}, world).attachedAt) expected.insert(at->site);
      CHECK(attachableCells(design, *rules, p) == expected);
    }
  }
}

TEST_CASE(
    "alg1 1B: the union equals running a robot from every perimeter pose, on grown structures") {
  // Larger designs than the exhaustive case above, with what the contour walk must get right:
  // design gaps inside the bounding box (end of row without a corner), a hole the structure
  // closes (a contour of its own that offers no start), a free-standing island, one-cell teeth,
  // and a 3-wide L whose arms leave the walk far from the anchor. Structures are grown from the
  // marker by attaching random adjacent design cells, seeded, and checked at every size.
  const char* designs[] = {
      "#######\n#######\n###M###\n#######\n#######\n",
      "M######\n#.....#\n#.....#\n#.....#\n#######\n",
      "M.....#\n#.....#\n#..#..#\n#.....#\n#######\n",
      "M.#.#.#.#\n#########\n",
      "##.##.\n######\n.#M###\n###..#\n#.####\n",
      "###\n###\n###\n###\n###\n###\n###\n###\nM##########\n###########\n###########\n",
  };
  std::mt19937_64 random(2006);
  std::size_t checked = 0;
  for (const char* text : designs) {
    INFO(text);
    const auto design = shape(text);
    const auto rules = alg1RuleSet().make(design, "1B");
    const std::size_t n = design.size();
    for (int run = 0; run < 60; ++run) {
      std::vector<Word> p(wordsFor(n));
      std::vector<Cell> blocks{Cell{0, 0}};
      CellSetRef{p}.set(static_cast<std::size_t>(design.indexOf({0, 0})));
      while (blocks.size() < n) {
        const std::vector<Cell> open = openSites(design, blocks, p);
        if (open.empty()) break;  // the rest of the design is not connected to the marker
        const Cell c = open[random() % open.size()];
        CellSetRef{p}.set(static_cast<std::size_t>(design.indexOf(c)));
        blocks.push_back(c);
        const DesignWorld world{design, CellSetView{p}};
        std::set<Cell> expected;
        for (const Pose& start : geometry::outerContour(blocks))
          if (auto at = runAlg1(Alg1Robot{start, false}, world).attachedAt)
            expected.insert(at->site);
        INFO("P = " << CellSetView{p}.count() << " blocks, the last at " << geometry::toString(c));
        REQUIRE(attachableCells(design, *rules, p) == expected);
        ++checked;
      }
    }
  }
  CHECK(checked > 5000);
}

TEST_CASE("alg1: designs and variants it cannot use are refused with a reason") {
  const auto noEdge = shape("M#\n");
  CHECK_THROWS_WITH(alg1RuleSet().make(noEdge, "1A"),
                    "alg1 variant 1A needs the design's `marker-edge` header: robots establish "
                    "their position at the marker's distinct face");
  const auto inward = shape("marker-edge = east\nM#\n");
  CHECK_THROWS_WITH(alg1RuleSet().make(inward, "1A"),
                    "alg1 variant 1A: the site beyond the marker's east face, (1, 0), is a design "
                    "cell, so the distinct edge is not on the boundary of the final shape (SPEC §2 "
                    "marker-edge); give a marker-edge that faces out of the design");
  CHECK_THROWS_AS(alg1RuleSet().make(noEdge, "2"), std::invalid_argument);
  CHECK_THROWS_WITH(alg1RuleSet().make(noEdge, "1D"),
                    "alg1: unknown variant '1D'; expected 1A, 1B or 1C");
  CHECK_NOTHROW(alg1RuleSet().make(noEdge, "1B"));
  CHECK_NOTHROW(alg1RuleSet().make(noEdge, ""));  // the CLI's default: 1B
}

TEST_CASE("alg1: the refusal names the site the robots would choose") {
  const auto design = shape("marker-edge = south\n##\nM#\n");
  const auto p = structureOf(design, {{0, 0}});
  const auto a = alg1RuleSet().make(design, "1A");
  CHECK(a->refusal(CellSetView{p}, {}, static_cast<std::size_t>(design.indexOf({0, 1}))) ==
        "no robot running Alg 1 attaches at (0, 1): a robot entering at the marker's distinct "
        "edge attaches at (1, 0)");
  const auto q = structureOf(design, {{0, 0}, {0, 1}});
  const auto b = alg1RuleSet().make(design, "1B");
  CHECK(b->refusal(CellSetView{q}, {}, static_cast<std::size_t>(design.indexOf({1, 0}))) ==
        "no robot running Alg 1 attaches at (1, 0): robots starting anywhere on the perimeter "
        "attach only at (1, 1)");
}

TEST_CASE("alg1 is correct on the library's valid designs") {
  // 1B with every marker (at most 30 cells); 1A where the design's marker-edge faces out.
  std::size_t designs = 0, withEdge = 0;
  for (const auto& [path, design] : test::validLibraryShapes("shapes", 30)) {
    ++designs;
    for (Cell m : design.cells()) {
      INFO(path << " with the marker at " << geometry::toString(m));
      CHECK(verify(design.withMarkerAt(m), "1B").verdict == Verdict::Correct);
    }
    const auto edge = design.markerEdge();
    if (edge && !design.contains(geometry::neighbour({0, 0}, *edge))) {
      ++withEdge;
      INFO(path << " under 1A");
      const auto v = verify(design, "1A");
      CHECK(v.verdict == Verdict::Correct);
      CHECK(v.stats.states == design.size());  // one chain
    }
  }
  CHECK(designs >= 30);
  CHECK(withEdge >= 5);
}

TEST_CASE("alg1 1B: the union equals running a robot from every perimeter pose, every design "
          "of at most 8 cells") {
  // Every free polyomino of 1 to 8 cells, holes included, in its four rotations (the walk
  // treats each heading in its own code), and every connected structure of it: the contour walk
  // against a robot run from each pose of the outer contour, both as make() gives it for these
  // sizes (pose by pose) and crossing straight stretches at once. The structures come in mask
  // order, so consecutive ones mostly differ in a few blocks (the walk's grid then flips those).
  // The design's marker is put on the structure's first block, as a search would have it.
  std::size_t structures = 0, designs = 0;
  for (int n = 1; n <= 8; ++n)
    geometry::forEachFreePolyomino(n, geometry::HoleClass::All, [&](const std::vector<Cell>& c) {
      std::vector<Cell> cells = c;
      for (int rotation = 0; rotation < 4; ++rotation) {
        ++designs;
        const geometry::ShapeMap base(cells);
        std::vector<std::unique_ptr<RuleSet>> rules, crossing, lines;  // one per marker cell
        std::vector<geometry::ShapeMap> marked;
        for (Cell m : base.cells()) marked.push_back(base.withMarkerAt(m));
        for (const geometry::ShapeMap& d : marked) {
          rules.push_back(alg1RuleSet().make(d, "1B"));
          crossing.push_back(makeAlg1AnyStart(d, Alg1Union::WalkCrossing));
          lines.push_back(makeAlg1AnyStart(d, Alg1Union::Lines));
        }
        const std::size_t k = base.size();
        for (std::uint32_t mask = 1; mask < (1u << k); ++mask) {
          // Connected? Grow from the lowest cell inside the mask.
          const std::size_t first = static_cast<std::size_t>(std::countr_zero(mask));
          std::uint32_t seen = 1u << first, frontier = seen;
          while (frontier) {
            std::uint32_t next = 0;
            for (std::size_t i = 0; i < k; ++i)
              if (frontier >> i & 1u)
                for (Direction dir : geometry::kDirections) {
                  const int j = base.indexOf(geometry::neighbour(base.cells()[i], dir));
                  if (j >= 0 && (mask >> j & 1u) && !(seen >> j & 1u)) next |= 1u << j;
                }
            seen |= next;
            frontier = next;
          }
          if (seen != mask) continue;
          // Cell indices are row-major in every translate, so index i names the same cell in
          // `base` and in each marked copy.
          const geometry::ShapeMap& design = marked[first];
          const std::vector<Word> p{Word{mask}};
          const DesignWorld world{design, CellSetView{p}};
          std::vector<Cell> blocks;
          for (std::size_t i = 0; i < k; ++i)
            if (mask >> i & 1u) blocks.push_back(design.cells()[i]);
          std::set<Cell> expected;
          for (const Pose& start : geometry::outerContour(blocks))
            if (auto at = runAlg1(Alg1Robot{start, false}, world).attachedAt)
              expected.insert(at->site);
          std::string name;
          for (Cell x : design.cells()) name += geometry::toString(x) + " ";
          INFO(name << "P = " << mask);
          REQUIRE(attachableCells(design, *rules[first], p) == expected);
          REQUIRE(attachableCells(design, *crossing[first], p) == expected);
          REQUIRE(attachableCells(design, *lines[first], p) == expected);
          ++structures;
        }
        for (Cell& x : cells) x = Cell{-x.y, x.x};
      }
    });
  CHECK(designs == 4 * (1 + 1 + 2 + 5 + 12 + 35 + 108 + 369));
  CHECK(structures == 96368);  // the connected structures of those designs, as enumerated
}

TEST_CASE("alg1 1B: the union equals running a robot from every perimeter pose on rows longer "
          "than a word") {
  // A 3 x 150 strip and a 2 x 70 one, marker in the middle of the lowest row: their rows hold more
  // cells than one 64-bit window of P, and runs start at every offset of a word; and the same
  // strips standing, whose columns are as long. Random connected structures (grown block by
  // block from the marker), the walk against a robot run from each pose of the outer contour,
  // both crossing straight stretches at once (make() does for these sizes) and pose by pose.
  std::mt19937_64 rng(7);
  for (const auto& [w, h] :
       {std::pair{150, 3}, std::pair{70, 2}, std::pair{3, 150}, std::pair{2, 70}}) {
    std::string text;
    for (int y = 0; y < h; ++y)
      text += y == h - 1 ? std::string(w / 2, '#') + "M" + std::string(w - w / 2 - 1, '#') + "\n"
                         : std::string(w, '#') + "\n";
    const geometry::ShapeMap design = shape(text);
    const auto rules = alg1RuleSet().make(design, "1B");
    const auto stepping = makeAlg1AnyStart(design, Alg1Union::Walk);
    const std::size_t words = (design.size() + 63) / 64;
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<Word> p(words, 0);
      std::vector<Cell> blocks{Cell{0, 0}};
      CellSetRef{p}.set(static_cast<std::size_t>(design.indexOf({0, 0})));
      const int target = 1 + static_cast<int>(rng() % (design.size() - 1));
      while (static_cast<int>(blocks.size()) < target) {
        const Cell from = blocks[rng() % blocks.size()];
        const Cell to = geometry::neighbour(from, geometry::kDirections[rng() % 4]);
        const int j = design.indexOf(to);
        if (j < 0 || CellSetView{p}.test(static_cast<std::size_t>(j))) continue;
        CellSetRef{p}.set(static_cast<std::size_t>(j));
        blocks.push_back(to);
      }
      const DesignWorld world{design, CellSetView{p}};
      std::set<Cell> expected;
      for (const Pose& start : geometry::outerContour(blocks))
        if (auto at = runAlg1(Alg1Robot{start, false}, world).attachedAt) expected.insert(at->site);
      INFO(w << " x " << h << ", trial " << trial << ", " << blocks.size() << " blocks");
      REQUIRE(attachableCells(design, *rules, p) == expected);
      REQUIRE(attachableCells(design, *stepping, p) == expected);
    }
  }
}

TEST_CASE("alg1 1B: crossing straight stretches at once gives the robots' sites on a 20 x 20 "
          "square") {
  // Structures grown block by block from the marker, half of them snaking (each block next to
  // one of the last few), which leaves channels one site wide and walls that end beside others.
  // After every block the walk crossing stretches (make() does at this size) is held to the walk
  // pose by pose, both kept by one rule set each, so the grid flips a block a call; the final
  // structure against a robot run from each pose of the outer contour.
  std::string text;
  for (int y = 0; y < 20; ++y)
    text += y == 0 ? std::string(10, '#') + "M" + std::string(9, '#') + "\n"
                   : std::string(20, '#') + "\n";
  const geometry::ShapeMap design = shape(text);
  const auto crossing = alg1RuleSet().make(design, "1B");
  const auto stepping = makeAlg1AnyStart(design, Alg1Union::Walk);
  std::mt19937_64 rng(11);
  std::size_t compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const bool snake = trial % 2 == 0;
    std::vector<Word> p((design.size() + 63) / 64, 0);
    std::vector<Cell> blocks{Cell{0, 0}};
    CellSetRef{p}.set(static_cast<std::size_t>(design.indexOf({0, 0})));
    const int target = 1 + static_cast<int>(rng() % (design.size() - 1));
    int tries = 0;
    while (static_cast<int>(blocks.size()) < target && ++tries < 100000) {
      const std::size_t recent = std::min<std::size_t>(blocks.size(), 3);
      const Cell from =
          snake ? blocks[blocks.size() - 1 - rng() % recent] : blocks[rng() % blocks.size()];
      const Cell to = geometry::neighbour(from, geometry::kDirections[rng() % 4]);
      const int j = design.indexOf(to);
      if (j < 0 || CellSetView{p}.test(static_cast<std::size_t>(j))) continue;
      CellSetRef{p}.set(static_cast<std::size_t>(j));
      blocks.push_back(to);
      INFO("trial " << trial << ", " << blocks.size() << " blocks");
      REQUIRE(attachableCells(design, *crossing, p) == attachableCells(design, *stepping, p));
      ++compared;
    }
    const DesignWorld world{design, CellSetView{p}};
    std::set<Cell> expected;
    for (const Pose& start : geometry::outerContour(blocks))
      if (auto at = runAlg1(Alg1Robot{start, false}, world).attachedAt) expected.insert(at->site);
    INFO("trial " << trial << ", " << blocks.size() << " blocks");
    REQUIRE(attachableCells(design, *crossing, p) == expected);
  }
  CHECK(compared > 10000);
}

TEST_CASE("alg1 1B/1C by masks: the walk's sites, and the robots', on random designs with holes "
          "of up to 500 cells") {
  // Rectangles with cells knocked out at random (holes, gaps in rows and columns, islands the
  // structure never reaches) and random polyominoes, of 1 to 8 words of P. Structures grow block
  // by block from the marker (so the masks' per-thread copies flip one cell a call), now and then
  // start again from the marker alone (a jump of many cells). After every block the rule set
  // make() gives for 1B and for 1C (masks at these sizes) is held to the walk pose by pose and
  // crossing stretches; every few blocks, on designs of at most 100 cells, to a robot run from
  // every pose of the outer contour; and 1A's site, where the design has an outward marker edge,
  // must be among 1B's. Where the box fits a word, the union by lines is held to the walk too.
  std::mt19937 rng(29);
  std::size_t compared = 0, robots = 0, trappedSeen = 0, withEdge = 0;
  for (int trial = 0; trial < 60; ++trial) {
    geometry::ShapeMap design;
    if (trial % 3 == 2) {
      design = test::randomDesign(rng, 10 + static_cast<int>(rng() % 140));
    } else {
      const int w = 2 + static_cast<int>(rng() % 30), h = 2 + static_cast<int>(rng() % 16);
      design = knockedOutBox(rng, w, h, trial % 3 == 0 ? 0.9 : 0.7);
    }
    if (trial == 58 || trial == 59) {  // 8 words: 30 x 17 with 0.9 kept is about 460 cells
      std::vector<Cell> cells;
      for (int y = 0; y < 17; ++y)
        for (int x = 0; x < 30; ++x)
          if ((x == 0 && y == 0) || rng() % 10 != 0) cells.push_back({x, y});
      design = geometry::ShapeMap(cells);
    }
    const std::size_t n = design.size();
    INFO("trial " << trial << ", " << n << " cells");
    const auto b = alg1RuleSet().make(design, "1B");
    const auto c = alg1RuleSet().make(design, "1C");
    const auto masks = makeAlg1AnyStart(design, Alg1Union::Masks);
    const auto walk = makeAlg1AnyStart(design, Alg1Union::Walk);
    const auto crossing = makeAlg1AnyStart(design, Alg1Union::WalkCrossing);
    const geometry::Box box = design.bounds();
    const auto lines = box.width() <= 62 && box.height() <= 62
                           ? makeAlg1AnyStart(design, Alg1Union::Lines)
                           : nullptr;
    std::unique_ptr<RuleSet> a;
    for (Direction e : geometry::kDirections)
      if (!design.contains(geometry::neighbour({0, 0}, e))) {
        geometry::ShapeMap::Header header = design.header();
        header.markerEdge = e;
        const geometry::ShapeMap edged(design.cells(), header);
        a = alg1RuleSet().make(edged, "1A");
        ++withEdge;
        break;
      }
    const std::size_t words = paddedWordsFor(n);
    const DesignMasks dm(design);
    for (int run = 0; run < 4; ++run) {
      std::vector<Word> p(words, 0);
      std::vector<Cell> blocks{Cell{0, 0}};
      CellSetRef{p}.set(static_cast<std::size_t>(design.indexOf({0, 0})));
      for (;;) {
        const auto expected = attachableCells(design, *walk, p);
        REQUIRE(attachableCells(design, *b, p) == expected);
        REQUIRE(attachableCells(design, *c, p) == expected);
        REQUIRE(attachableCells(design, *masks, p) == expected);
        REQUIRE(attachableCells(design, *crossing, p) == expected);
        if (lines) REQUIRE(attachableCells(design, *lines, p) == expected);
        if (a) {
          const auto one = attachableCells(design, *a, p);
          CHECK(one.size() <= 1);
          CHECK(std::includes(expected.begin(), expected.end(), one.begin(), one.end()));
        }
        if (n <= 100 && blocks.size() % 5 == 1) {
          const DesignWorld world{design, CellSetView{p}};
          std::set<Cell> ran;
          for (const Pose& start : geometry::outerContour(blocks))
            if (auto at = runAlg1(Alg1Robot{start, false}, world).attachedAt) ran.insert(at->site);
          REQUIRE(ran == expected);
          ++robots;
        }
        CellBits<kMaxWords> bits;
        for (std::size_t i = 0; i < words; ++i) bits.w[i] = p[i];
        if (dm.unreachable(bits).any()) ++trappedSeen;
        ++compared;
        const std::vector<Cell> open = openSites(design, blocks, p);
        if (open.empty() || rng() % 200 == 0) break;
        const Cell next = open[rng() % open.size()];
        CellSetRef{p}.set(static_cast<std::size_t>(design.indexOf(next)));
        blocks.push_back(next);
      }
    }
  }
  CHECK(compared > 15000);
  CHECK(robots > 500);
  CHECK(trappedSeen > 1000);  // the masks' trapped filter is exercised
  CHECK(withEdge > 20);
}

TEST_CASE("alg1 1B by lines: the walk's sites on states in key order, random designs with holes") {
  // The union by lines keeps its lines from one call to the next and recomputes only those the
  // blocks that differ can change, so it is held to the walk pose by pose in the order the
  // explorer asks: the reachable structures of 1B layer by layer (successors by the walk), each
  // layer in key order (at most 150 of it go on: the lowest keys, or a random sample, by turns);
  // then the same structures shuffled (jumps of many blocks both ways). Designs: rectangles up to
  // 62 wide with cells knocked out (holes, so that structures enclosing empty sites are reached),
  // random polyominoes whose box fits a word, and the 129- and 171-cell Ls with arms 3 wide.
  std::mt19937 rng(41);
  std::size_t compared = 0, trapped = 0, designs = 0;
  const auto sitesOf = [](const RuleSet& rules, const std::vector<Word>& p) {
    std::vector<Word> out(p.size());
    rules.attachable(CellSetView{p}, {}, CellSetRef{out});
    return out;
  };
  const auto keyLess = [](const std::vector<Word>& a, const std::vector<Word>& b) {
    return a < b;  // word 0 most significant, as the explorer sorts
  };
  for (int trial = 0; trial < 30; ++trial) {
    geometry::ShapeMap design;
    if (trial < 2) {
      const int arm = trial == 0 ? 23 : 30;
      std::vector<Cell> cells;
      for (int y = 0; y < arm; ++y)
        for (int x = 0; x < arm; ++x)
          if (x < 3 || y < 3) cells.push_back({x, y});
      design = geometry::ShapeMap(cells);
    } else if (trial % 3 == 2) {
      do design = test::randomDesign(rng, 10 + static_cast<int>(rng() % 190));
      while (design.bounds().width() > 62 || design.bounds().height() > 62);
    } else {
      const int w = 2 + static_cast<int>(rng() % 61), h = 2 + static_cast<int>(rng() % 7);
      design = knockedOutBox(rng, w, h, trial % 3 == 0 ? 0.92 : 0.75);
    }
    ++designs;
    const std::size_t n = design.size(), words = paddedWordsFor(n);
    INFO("trial " << trial << ", " << n << " cells");
    const auto walk = makeAlg1AnyStart(design, Alg1Union::Walk);
    const auto lines = makeAlg1AnyStart(design, Alg1Union::Lines);
    const auto made = alg1RuleSet().make(design, "1B");  // by lines beyond one word
    const DesignMasks dm(design);
    std::vector<std::vector<Word>> layer(1, std::vector<Word>(words, 0)), seen;
    CellSetRef{layer[0]}.set(static_cast<std::size_t>(design.indexOf({0, 0})));
    for (int depth = 0; !layer.empty(); ++depth) {
      std::sort(layer.begin(), layer.end(), keyLess);
      std::vector<std::vector<Word>> next;
      for (const std::vector<Word>& p : layer) {
        const std::vector<Word> expected = sitesOf(*walk, p);
        REQUIRE(sitesOf(*lines, p) == expected);
        if (n > 64) REQUIRE(sitesOf(*made, p) == expected);
        CellBits<kMaxWords> bits;
        for (std::size_t i = 0; i < words; ++i) bits.w[i] = p[i];
        if (dm.unreachable(bits).any()) ++trapped;
        ++compared;
        for (std::size_t w = 0; w < words; ++w)
          for (Word d = expected[w]; d != 0; d &= d - 1) {
            next.push_back(p);
            CellSetRef{next.back()}.set(w * 64 + static_cast<std::size_t>(std::countr_zero(d)));
          }
        seen.push_back(p);
      }
      std::sort(next.begin(), next.end(), keyLess);
      next.erase(std::unique(next.begin(), next.end()), next.end());
      if (next.size() > 150) {
        if (depth % 2 == 1) std::shuffle(next.begin(), next.end(), rng);
        next.resize(150);
      }
      layer = std::move(next);
    }
    std::shuffle(seen.begin(), seen.end(), rng);
    for (const std::vector<Word>& p : seen) {
      REQUIRE(sitesOf(*lines, p) == sitesOf(*walk, p));
      ++compared;
    }
  }
  CHECK(designs == 30);
  CHECK(compared > 100000);
  CHECK(trapped > 2000);  // the trapped filter (structures with a hole) is exercised
}

TEST_CASE("alg1 1B/1C on a design beyond the explicit search's size is made without the lines") {
  // A 40 x 40 square fits the lines' 62 x 62 box but not DesignMasks' cell limit: the rule set
  // must still be made, since the symbolic engines take such designs and the command line makes
  // the rule set before it chooses an engine.
  std::vector<Cell> cells;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) cells.push_back({x, y});
  const geometry::ShapeMap square = geometry::ShapeMap(cells).withMarkerAt({20, 20});
  REQUIRE(square.size() > kMaxVerifierCells);
  CHECK_THROWS_AS(makeAlg1AnyStart(square, Alg1Union::Lines), std::invalid_argument);
  CHECK_NOTHROW(alg1RuleSet().make(square, "1B"));
  CHECK_NOTHROW(alg1RuleSet().make(square, "1C"));
}

namespace {

// The rule set's attachable() alone: the model then takes its plain checks (the trapped flood on
// every state) instead of the kernel's.
class AttachableOnly final : public RuleSet {
 public:
  explicit AttachableOnly(const RuleSet& rules) : rules_(rules) {}
  void attachable(CellSetView p, std::span<const std::uint8_t> protocol,
                  CellSetRef out) const override {
    rules_.attachable(p, protocol, out);
  }

 private:
  const RuleSet& rules_;
};

template <std::size_t K>
void checkKernel(const geometry::ShapeMap& design, std::mt19937& rng, std::size_t& compared,
                 std::size_t& trapped) {
  const auto made = alg1RuleSet().make(design, "1B");
  const auto walk = makeAlg1AnyStart(design, Alg1Union::Walk);
  const auto* kernel = dynamic_cast<const SiteKernel<K>*>(made.get());
  REQUIRE(kernel != nullptr);
  const DesignMasks masks(design);
  REQUIRE(masks.words() == K);
  // The reachable structures layer by layer in key order (at most 120 of a layer go on), each
  // held to the walk through the kernel.
  std::vector<CellBits<K>> layer(1);
  layer[0].set(static_cast<std::size_t>(design.indexOf({0, 0})));
  const auto keyLess = [](const CellBits<K>& a, const CellBits<K>& b) { return a.w < b.w; };
  while (!layer.empty()) {
    std::sort(layer.begin(), layer.end(), keyLess);
    std::vector<CellBits<K>> next;
    for (const CellBits<K>& p : layer) {
      CellBits<K> expected;
      walk->attachable(CellSetView{p.w}, {}, CellSetRef{expected.w});
      REQUIRE(kernel->kernelSites(p, masks.neighbours(p)).w == expected.w);
      if (masks.unreachable(p).any()) ++trapped;
      ++compared;
      expected.forEach([&](std::size_t site) {
        next.push_back(p);
        next.back().set(site);
      });
    }
    std::sort(next.begin(), next.end(), keyLess);
    next.erase(std::unique(next.begin(), next.end(),
                           [](const CellBits<K>& a, const CellBits<K>& b) { return a.w == b.w; }),
               next.end());
    if (next.size() > 120) {
      std::shuffle(next.begin(), next.end(), rng);
      next.resize(120);
    }
    layer = std::move(next);
  }
  // The whole search: the model through the kernel against the model through attachable().
  const AttachableOnly plain(*made);
  SearchOptions o;
  o.exploreAll = true;
  o.maxStates = 100000;
  const Verification a = verifyModel(design, masks, *made, StructureModel<K>(masks, *made), o);
  const Verification b = verifyModel(design, masks, plain, StructureModel<K>(masks, plain), o);
  CHECK(a.stats.states == b.stats.states);
  CHECK(a.stats.transitions == b.stats.transitions);
  CHECK(a.stats.layerStates == b.stats.layerStates);
  CHECK(a.stats.violations == b.stats.violations);
  CHECK(a.verdict == b.verdict);
}

}  // namespace

TEST_CASE("alg1 1B through the model's kernel: the walk's sites, and the plain model's search") {
  // The explorer's model calls the rule set as a SiteKernel, by masks or by lines, and then
  // checks trapped sites only where P's Euler characteristic allows an enclosed region. Random
  // polyominoes (holes and ragged rows) of one to three words, and rectangles with cells knocked
  // out, so that structures enclosing empty sites are reached.
  std::mt19937 rng(29);
  std::size_t compared = 0, trapped = 0;
  for (int trial = 0; trial < 24; ++trial) {
    geometry::ShapeMap design;
    if (trial % 2 == 0) {
      do design = test::randomDesign(rng, 8 + static_cast<int>(rng() % 180));
      while (design.bounds().width() > 62 || design.bounds().height() > 62);
    } else {
      const int w = 3 + static_cast<int>(rng() % 40), h = 2 + static_cast<int>(rng() % 5);
      design = knockedOutBox(rng, w, h, 0.85);
    }
    INFO("trial " << trial << ", " << design.size() << " cells");
    switch (paddedWordsFor(design.size())) {
      case 1: checkKernel<1>(design, rng, compared, trapped); break;
      case 2: checkKernel<2>(design, rng, compared, trapped); break;
      default: checkKernel<3>(design, rng, compared, trapped); break;
    }
  }
  CHECK(compared > 20000);
  CHECK(trapped > 200);
}
