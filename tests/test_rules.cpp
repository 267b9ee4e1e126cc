// The built-in rule sets of SPEC §3 (adjacent, physical, row) on hand-built partial structures,
// their refusal reasons, and state spaces small enough to count by hand.

#include <catch2/catch.hpp>
#include <set>
#include <string>
#include <vector>

#include "geometry/ShapeMap.h"
#include "geometry/ShapeParser.h"
#include "verifier/DesignMasks.h"
#include "verifier/Explorer.h"
#include "verifier/RuleSet.h"
#include "verifier/SiteKernel.h"

using cairn::geometry::Cell;
using cairn::geometry::ShapeMap;
using namespace cairn::verifier;

namespace {

ShapeMap shape(const char* text) { return cairn::geometry::parseShape(text, "test.shape"); }

// The attachable sites of `rule` for the structure made of the marker and `blocks`.
std::set<Cell> attachableSites(const char* rule, const ShapeMap& design,
                               const std::vector<Cell>& blocks) {
  const auto rules = ruleSetNamed(rule).make(design, "");
  std::vector<Word> p(paddedWordsFor(design.size()), 0), out(p.size(), 0);
  CellSetRef{p}.set(static_cast<std::size_t>(design.indexOf({0, 0})));
  for (Cell c : blocks) CellSetRef{p}.set(static_cast<std::size_t>(design.indexOf(c)));
  rules->attachable(CellSetView{p}, {}, CellSetRef{out});
  std::set<Cell> sites;
  for (std::size_t i = 0; i < design.size(); ++i)
    if (CellSetView{out}.test(i)) sites.insert(design.cells()[i]);
  return sites;
}

std::string refusalOf(const char* rule, const ShapeMap& design, const std::vector<Cell>& blocks,
                      Cell site) {
  const auto rules = ruleSetNamed(rule).make(design, "");
  std::vector<Word> p(paddedWordsFor(design.size()), 0);
  CellSetRef{p}.set(static_cast<std::size_t>(design.indexOf({0, 0})));
  for (Cell c : blocks) CellSetRef{p}.set(static_cast<std::size_t>(design.indexOf(c)));
  return rules->refusal(CellSetView{p}, {}, static_cast<std::size_t>(design.indexOf(site)));
}

Verification verifyAll(const ShapeMap& design, const char* rule) {
  const auto rules = ruleSetNamed(rule).make(design, "");
  SearchOptions o;
  o.exploreAll = true;
  return explore(design, *rules, rule, o);
}

ShapeMap bar4WithMarkerAt(int m) {
  std::vector<Cell> cells;
  for (int x = 0; x < 4; ++x) cells.push_back({x - m, 0});
  return ShapeMap(cells);
}

// A 3 x 3 square with the marker in the top-left corner: x = 0..2, y = 0..-2.
const char* kSquare3 =
    "M##\n"
    "###\n"
    "###\n";

}  // namespace

TEST_CASE("the registry lists the six rule sets in order and names them in errors") {
  std::vector<std::string> names;
  for (const auto& r : ruleSets()) names.push_back(r.name);
  CHECK(names == std::vector<std::string>{"adjacent", "physical", "row", "alg2", "alg2-fixed", "alg1"});
  for (const auto& r : ruleSets()) {
    CHECK_FALSE(r.description.empty());
    CHECK_FALSE(r.source.empty());
  }
  CHECK(findRuleSet("row") == &ruleSetNamed("row"));
  CHECK(findRuleSet("rows") == nullptr);
  CHECK_THROWS_WITH(ruleSetNamed("rows"),
                    "unknown rule set 'rows'; the rule sets are: adjacent, physical, row, alg2, "
                    "alg2-fixed, alg1");
}

TEST_CASE("the registry marks the known-unsafe reference rule sets as baselines") {
  std::vector<std::string> baselines;
  for (const auto& r : ruleSets())
    if (r.baseline) baselines.push_back(r.name);
  // SPEC §4.2: physical, adjacent and the literal alg2; the paper's own rules are not.
  CHECK(baselines == std::vector<std::string>{"adjacent", "physical", "alg2"});
}

TEST_CASE("adjacent permits every empty site next to the structure") {
  const ShapeMap d = shape(kSquare3);
  CHECK(attachableSites("adjacent", d, {}) == std::set<Cell>{{1, 0}, {0, -1}});
  // (1, -1) is between (1, 0) and (1, -2): adjacent does not care.
  CHECK(attachableSites("adjacent", d, {{1, 0}, {0, -1}, {0, -2}, {1, -2}}) ==
        std::set<Cell>{{2, 0}, {1, -1}, {2, -2}});
}

TEST_CASE("physical refuses a site between two blocks, with the reason") {
  const ShapeMap d = shape(kSquare3);
  const std::vector<Cell> p = {{1, 0}, {0, -1}, {0, -2}, {1, -2}};
  CHECK(attachableSites("physical", d, p) == std::set<Cell>{{2, 0}, {2, -2}});
  CHECK(refusalOf("physical", d, p, {1, -1}) ==
        "(1, -1) is blocked: (1, -2) and (1, 0) hold blocks on opposite sides of it (Fig. 2A)");
  CHECK(refusalOf("physical", d, p, {2, -1}) == "(2, -1) is not adjacent to the structure");
}

TEST_CASE("row refuses a second separated block in a row, and names the block it would face") {
  const ShapeMap d = shape(kSquare3);
  // The top row is full and (2, -1) started the middle row: (0, -1), below the marker, would be
  // separated from (2, -1) by (1, -1).
  const std::vector<Cell> p = {{1, 0}, {2, 0}, {2, -1}};
  CHECK(attachableSites("row", d, p) == std::set<Cell>{{1, -1}, {2, -2}});
  CHECK(attachableSites("physical", d, p) == std::set<Cell>{{0, -1}, {1, -1}, {2, -2}});
  CHECK(refusalOf("row", d, p, {0, -1}) ==
        "the block at (0, 0) (north of (0, -1)) disagrees: the row of (0, -1) already holds a "
        "block at (2, -1) and neither (-1, -1) nor (1, -1) holds one, so the new block would be "
        "separated from it (Fig. 2B)");
  // The column rule: (0, -1) and (0, -2)... here (1, -2) would start a second block in column 1.
  const std::vector<Cell> q = {{0, -1}, {0, -2}, {1, 0}};
  CHECK(attachableSites("row", d, q) == std::set<Cell>{{2, 0}, {1, -1}});
  CHECK(refusalOf("row", d, q, {1, -2}) ==
        "the block at (0, -2) (west of (1, -2)) disagrees: the column of (1, -2) already holds a "
        "block at (1, 0) and neither (1, -3) nor (1, -1) holds one, so the new block would be "
        "separated from it (Fig. 2B)");
}

TEST_CASE("row treats a design gap as the end of a row") {
  // Two runs in the bottom row, separated by a deliberate gap at (2, -1): starting the east run
  // is allowed although the west run holds a block.
  const ShapeMap d = shape(
      "M####\n"
      "##.##\n");
  CHECK(attachableSites("row", d, {{1, 0}, {2, 0}, {3, 0}, {0, -1}}) ==
        std::set<Cell>{{4, 0}, {1, -1}, {3, -1}});
  // Without the gap (3, -1) would be separated from (0, -1) in one row.
  const ShapeMap full = shape(
      "M####\n"
      "#####\n");
  CHECK(attachableSites("row", full, {{1, 0}, {2, 0}, {3, 0}, {0, -1}}) ==
        std::set<Cell>{{4, 0}, {1, -1}});
}

// 2 x 2 square, marker at the south-west corner: M = (0,0), (1,0), (0,1), (1,1).
// Every subset containing M that is connected is reachable, and no rule refuses anything here:
//   no cell of a 2 x 2 has two opposite design neighbours (never blocked); under `row` a site
//   with one neighbour has an empty row or column (each row and column has two cells and the
//   site's neighbour is in the other one), and a site with two neighbours is a corner.
//   layer 0: {M}                          -> 2 sites: (1,0), (0,1)
//   layer 1: {M,(1,0)}, {M,(0,1)}          -> 2 sites each
//   layer 2: the three 3-sets with M        -> 1 site each
//   layer 3: the full square                -> 0
// states = 1 + 2 + 3 + 1 = 7, transitions = 2 + 4 + 3 = 9, all four cells are always on the
// bounding box (never trapped) and there is always an attachable site (no dead end).
TEST_CASE("2 x 2 square with the marker at a corner: 7 states, 9 transitions for every rule") {
  const ShapeMap d = shape(
      "##\n"
      "M#\n");
  for (const char* rule : {"adjacent", "physical", "row"}) {
    INFO(rule);
    const Verification v = verifyAll(d, rule);
    CHECK(v.verdict == Verdict::Correct);
    CHECK(v.stats.states == 7);
    CHECK(v.stats.transitions == 9);
    CHECK(v.stats.layerStates == std::vector<std::uint64_t>{1, 2, 3, 1});
    CHECK(v.stats.violations == std::array<std::uint64_t, 3>{0, 0, 0});
  }
}

// L-tromino (0,0), (1,0), (0,1).
//   marker at the corner (0,0): {M} -> (1,0), (0,1); each pair -> the last cell; states 4,
//     transitions 2 + 1 + 1 = 4.
//   marker at the end of an arm, (1,0): cells M, (-1,0), (-1,1): {M} -> (-1,0) -> (-1,1);
//     states 3, transitions 2. Under `row` the second step has an empty row (the row of (-1,1)
//     is that cell alone) and the first an empty column.
TEST_CASE("L-tromino: 4 states from the corner, 3 from an arm's end") {
  const ShapeMap corner = shape(
      "#.\n"
      "M#\n");
  const ShapeMap arm = shape(
      "#.\n"
      "#M\n");
  for (const char* rule : {"adjacent", "physical", "row"}) {
    INFO(rule);
    const Verification a = verifyAll(corner, rule);
    CHECK(a.verdict == Verdict::Correct);
    CHECK(a.stats.states == 4);
    CHECK(a.stats.transitions == 4);
    const Verification b = verifyAll(arm, rule);
    CHECK(b.verdict == Verdict::Correct);
    CHECK(b.stats.states == 3);
    CHECK(b.stats.transitions == 2);
  }
}

// 1 x 4 bar, marker at cell m (0-based from the west). A structure is an interval [a, b]
// containing m, every interval is reachable, and each interval offers its two ends:
//   states = (m + 1)(4 - m): 4, 6, 6, 4;
//   transitions = sum over the intervals of [a > 0] + [b < 3]:
//     m = 0: the intervals [0, b], b < 3 offer 1 each: 3;
//     m = 1: a = 1 offers the west end for b = 1..3 (3), b < 3 the east end for a = 0, 1 (2 x 2):
//     7; by symmetry m = 2: 7, m = 3: 3.
// In a bar nothing is ever blocked (P is an interval) or trapped (all on the box edge), and under
// `row` the column of every site is the site alone.
TEST_CASE("1 x 4 bar: states are the intervals containing the marker") {
  const std::uint64_t states[] = {4, 6, 6, 4};
  const std::uint64_t transitions[] = {3, 7, 7, 3};
  for (int m = 0; m < 4; ++m)
    for (const char* rule : {"adjacent", "physical", "row"}) {
      INFO("marker " << m << " rule " << rule);
      const Verification v = verifyAll(bar4WithMarkerAt(m), rule);
      CHECK(v.verdict == Verdict::Correct);
      CHECK(v.stats.states == states[m]);
      CHECK(v.stats.transitions == transitions[m]);
      CHECK(v.stats.layers == 4);
    }
}

TEST_CASE("a 3 x 3 square has blocked sites under adjacent and physical but not under row") {
  const ShapeMap d = shape(kSquare3);
  for (const char* rule : {"adjacent", "physical"}) {
    INFO(rule);
    const Verification v = verifyAll(d, rule);
    CHECK(v.verdict == Verdict::Counterexample);
    CHECK(v.stats.violations[static_cast<int>(Property::Blocked)] > 0);
    REQUIRE(v.counterexample);
    CHECK(v.counterexample->kind == Property::Blocked);
  }
  const Verification row = verifyAll(d, "row");
  CHECK(row.verdict == Verdict::Correct);
  CHECK(row.stats.violations == std::array<std::uint64_t, 3>{0, 0, 0});
}

TEST_CASE("masks: rows end at design gaps, trapped sites see through holes of the design") {
  // A ring with a hole at (0, -1). Only (1, -1) is off the bounding box's edge, so it is the one
  // site that can be trapped; the hole is passable empty space connecting (0, 0), (-1, -1),
  // (1, -1) and (0, -2).
  const ShapeMap ring = shape(
      "#M##\n"
      "#.##\n"
      "####\n");
  const DesignMasks m(ring);
  CHECK(m.rowCount() == 4);     // y=0: 1 run; y=-1: 2 runs, split by the hole; y=-2: 1
  CHECK(m.columnCount() == 5);  // x=0 is split by the hole into (0, 0) and (0, -2)
  auto allBut = [&](const std::vector<Cell>& free) {
    CellBits<1> b = m.all<1>();
    for (Cell c : free) b.reset(static_cast<std::size_t>(ring.indexOf(c)));
    return b;
  };
  auto only = [&](Cell c) {
    CellBits<1> b;
    b.set(static_cast<std::size_t>(ring.indexOf(c)));
    return b;
  };
  // Every block placed but (1, -1): its neighbours and the hole's are all blocks.
  CHECK(m.unreachable(allBut({{1, -1}})) == only({1, -1}));
  // (-1, -1) free too: it is on the edge, and the hole joins it to (1, -1).
  CHECK(m.unreachable(allBut({{1, -1}, {-1, -1}})).none());
  // (2, -1) free: directly next to (1, -1).
  CHECK(m.unreachable(allBut({{1, -1}, {2, -1}})).none());
  CHECK(m.blockedSites(allBut({{1, -1}})) == only({1, -1}));  // (1, 0) above, (1, -2) below
}

TEST_CASE("rules: a cell set of any width gives the sites of the design's own width") {
  // 12 x 12 = 144 cells: the design's width is 3 words (paddedWordsFor), a caller's may be 4
  // (the next power of two, which the drivers' withKeyWidth pads to) or more. The own width runs
  // at its compile-time width, the others through the widening fallback: every width must give
  // the same sites, on structures no search reaches as well (the rules are functions of P alone).
  std::string text;
  for (int y = 0; y < 12; ++y) text += std::string(y == 6 ? "######M#####" : "############") + "\n";
  const ShapeMap design = shape(text.c_str());
  REQUIRE(design.size() == 144);
  const std::size_t ownWords = paddedWordsFor(design.size());
  REQUIRE(ownWords == 3);
  std::uint64_t seed = 0x9e3779b97f4a7c15ULL;
  auto next = [&] {
    seed ^= seed << 13, seed ^= seed >> 7, seed ^= seed << 17;
    return seed;
  };
  for (const char* rule : {"adjacent", "physical", "row"}) {
    const auto rules = ruleSetNamed(rule).make(design, "");
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<Word> own(ownWords, 0);
      for (std::size_t i = 0; i < design.size(); ++i)
        if (next() % 5 < static_cast<std::uint64_t>(1 + trial % 4)) CellSetRef{own}.set(i);
      std::vector<Word> ownOut(ownWords, 0);
      rules->attachable(CellSetView{own}, {}, CellSetRef{ownOut});
      for (std::size_t words : {std::size_t{4}, std::size_t{5}, std::size_t{8}}) {
        std::vector<Word> p(words, 0), out(words, ~Word{0});
        for (std::size_t i = 0; i < ownWords; ++i) p[i] = own[i];
        rules->attachable(CellSetView{p}, {}, CellSetRef{out});
        INFO(rule << ", trial " << trial << ", " << words << " words");
        for (std::size_t i = 0; i < words; ++i) CHECK(out[i] == (i < ownWords ? ownOut[i] : 0));
      }
    }
  }
}

TEST_CASE("rules: one-word designs give one set of sites at every width and to the model") {
  // Designs of at most 64 cells run at one word, where row looks its rows and columns up per
  // chunk of cells (or, on a rectangle, finds them by word arithmetic) and the explorer's model
  // calls the rule directly (SiteKernel) with the neighbour masks it computed itself; wider cell
  // sets take the run-by-run masks. Gaps split rows, a hole splits columns, a design of exactly
  // 64 cells fills the word, and bars one cell wide or high are rectangles of one-cell runs.
  std::string full;
  for (int y = 0; y < 8; ++y) full += std::string(y == 4 ? "###M####" : "########") + "\n";
  const std::vector<std::string> texts = {
      "#M##\n#.##\n####\n",
      "##.####\n###M#.#\n#.##..#\n#######\n##.##.#\n",
      "#######\n#######\n#######\n###M###\n#######\n#######\n#######\n",
      full,
      "#####\n##M##\n#####\n",
      "###M######\n",
      "#\n#\nM\n#\n#\n"};
  std::uint64_t seed = 0x2545f4914f6cdd1dULL;
  auto next = [&] {
    seed ^= seed << 13, seed ^= seed >> 7, seed ^= seed << 17;
    return seed;
  };
  for (const std::string& text : texts) {
    const ShapeMap design = shape(text.c_str());
    REQUIRE(paddedWordsFor(design.size()) == 1);
    const DesignMasks masks(design);
    for (const char* rule : {"adjacent", "physical", "row"}) {
      const auto rules = ruleSetNamed(rule).make(design, "");
      const auto* kernel = dynamic_cast<const SiteKernel<1>*>(rules.get());
      REQUIRE(kernel != nullptr);
      for (int trial = 0; trial < 400; ++trial) {
        CellBits<1> p;
        for (std::size_t i = 0; i < design.size(); ++i)
          if (next() % 6 < static_cast<std::uint64_t>(1 + trial % 5)) p.set(i);
        std::vector<Word> own(1, p.w[0]), ownOut(1, 0);
        rules->attachable(CellSetView{own}, {}, CellSetRef{ownOut});
        INFO(rule << " on\n" << text << "trial " << trial);
        CHECK(kernel->kernelSites(p, masks.neighbours(p)).w[0] == ownOut[0]);
        for (std::size_t words : {std::size_t{2}, std::size_t{8}}) {
          std::vector<Word> wide(words, 0), out(words, ~Word{0});
          wide[0] = p.w[0];
          rules->attachable(CellSetView{wide}, {}, CellSetRef{out});
          CHECK(out[0] == ownOut[0]);
          for (std::size_t i = 1; i < words; ++i) CHECK(out[i] == 0);
        }
      }
    }
  }
}
