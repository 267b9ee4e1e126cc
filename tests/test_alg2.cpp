// The `alg2` rule set (Alg 2's block protocol read literally, SPEC §3) and `alg2-fixed`.
// Face states are checked by hand on the paper's Fig. 5; state spaces are counted by hand on tiny
// designs; the findings of docs/rules-alg1-alg2.md are asserted: the literal protocol dead-ends
// (shortest counterexample: one attachment on the L-tromino) but never blocks or traps a site,
// and alg2-fixed reaches exactly the states and transitions of `row`.

#include <algorithm>
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "geometry/ShapeParser.h"
#include "verifier/Explorer.h"
#include "verifier/rules/Alg2.h"
#include "verifier/rules/Alg2Fixed.h"
#include "verifier/rules/Row.h"
#include "tests/ShapeLibrary.h"

using namespace cairn;
using namespace cairn::verifier;
using geometry::Cell;
using geometry::Direction;

namespace {

constexpr Direction E = Direction::East, N = Direction::North, W = Direction::West,
                    S = Direction::South;

geometry::ShapeMap shape(const std::string& grid) { return geometry::parseShape(grid, "test"); }

// One run of the protocol, attachment by attachment, as a robot team would drive it.
class ProtocolRun {
 public:
  ProtocolRun(geometry::ShapeMap design, const RuleSetInfo& info)
      : design_(std::move(design)),
        rules_(info.make(design_, "")),
        p_(wordsFor(design_.size())),
        protocol_(rules_->protocolBytes()) {
    CellSetRef{p_}.set(index({0, 0}));
    rules_->initialProtocol(protocol_);
  }

  bool attachable(Cell c) const {
    std::vector<Word> out(p_.size());
    rules_->attachable(CellSetView{p_}, protocol_, CellSetRef{out});
    return CellSetView{out}.test(index(c));
  }
  std::size_t attachableCount() const {
    std::vector<Word> out(p_.size());
    rules_->attachable(CellSetView{p_}, protocol_, CellSetRef{out});
    return CellSetView{out}.count();
  }
  void attach(Cell c) {
    INFO("attaching at " << geometry::toString(c));
    REQUIRE(attachable(c));
    std::vector<std::uint8_t> next(protocol_.size());
    rules_->attach(CellSetView{p_}, protocol_, index(c), next);
    CellSetRef{p_}.set(index(c));
    protocol_ = std::move(next);
  }
  FaceState face(Cell c, Direction d) const { return faceState(protocol_, index(c), d); }
  std::string refusal(Cell c) const {
    return rules_->refusal(CellSetView{p_}, protocol_, index(c));
  }
  const std::vector<std::uint8_t>& protocol() const { return protocol_; }

 private:
  std::size_t index(Cell c) const {
    const int i = design_.indexOf(c);
    REQUIRE(i >= 0);
    return static_cast<std::size_t>(i);
  }

  geometry::ShapeMap design_;
  std::unique_ptr<RuleSet> rules_;
  std::vector<Word> p_;
  std::vector<std::uint8_t> protocol_;
};

Verification verify(const geometry::ShapeMap& design, const RuleSetInfo& info,
                    bool exploreAll = false) {
  const auto rules = info.make(design, "");
  SearchOptions options;
  options.exploreAll = exploreAll;
  return explore(design, *rules, info.name, options);
}

std::vector<Cell> cells(std::initializer_list<std::pair<int, int>> list) {
  std::vector<Cell> out;
  for (auto [x, y] : list) out.push_back({x, y});
  return out;
}

std::string square(int n, Cell marker) {
  std::string s;
  for (int y = n - 1; y >= 0; --y) {
    for (int x = 0; x < n; ++x) s += Cell{x, y} == marker ? 'M' : '#';
    s += '\n';
  }
  return s;
}


}  // namespace

TEST_CASE("alg2: the marker's faces start open, or closed toward design-empty sites") {
  // M# / #. : east and south of the marker are design sites, west and north are not.
  const ProtocolRun run(shape("M#\n#.\n"), alg2RuleSet());
  CHECK(run.face({0, 0}, E) == FaceState::Open);
  CHECK(run.face({0, 0}, S) == FaceState::Open);
  CHECK(run.face({0, 0}, W) == FaceState::Closed);
  CHECK(run.face({0, 0}, N) == FaceState::Closed);
  CHECK(run.protocol() == std::vector<std::uint8_t>{0, 0b01000001, 0});  // cells row-major
}

TEST_CASE("alg2: Fig. 5, the row lock and the done and corner messages") {
  // Fig. 5 with the marker at the east end of the lower row of blocks: design
  //   ###M#    y =  0: the lower row of blocks is x = -3..0, (1, 0) stays empty
  //   .####    y = -1: sites 1..4 are x = -3..0; site 1 (-3, -1) is not in the design
  //   .####    y = -2
  // The row is built westwards from the marker, so each new block's south face is f(open) =
  // open, copied from its east neighbour, until (-3, 0), whose south site is design-empty.
  ProtocolRun run(shape("###M#\n.####\n.####\n"), alg2RuleSet());
  for (Cell c : cells({{-1, 0}, {-2, 0}, {-3, 0}})) run.attach(c);
  // (A): closed, open, open, open.
  CHECK(run.face({-3, 0}, S) == FaceState::Closed);
  CHECK(run.face({-2, 0}, S) == FaceState::Open);
  CHECK(run.face({-1, 0}, S) == FaceState::Open);
  CHECK(run.face({0, 0}, S) == FaceState::Open);
  CHECK(run.face({0, 0}, E) == FaceState::Open);  // (1, 0) and its column are empty

  SECTION("attaching at site 4") {
    // (B) the robot at site 4 is granted through an open face: the lock travels west along the
    // lower row and closes the south faces over sites 3 and 2, stopping at (-3, 0), whose site
    // is not in the design, and east at once ((1, 0) holds no block). (C) after the attachment
    // the asking block's face is done and its west neighbour's, over site 3, corner.
    run.attach({0, -1});
    CHECK(run.face({0, 0}, S) == FaceState::Done);
    CHECK(run.face({-1, 0}, S) == FaceState::Corner);
    CHECK(run.face({-2, 0}, S) == FaceState::Closed);
    CHECK(run.face({-3, 0}, S) == FaceState::Closed);
    // The new block, as the paper gives it: north done; west corner = f(done) (its north block's
    // west face is done); east open = f(open); south open (no block beside it).
    CHECK(run.face({0, -1}, N) == FaceState::Done);
    CHECK(run.face({0, -1}, W) == FaceState::Corner);
    CHECK(run.face({0, -1}, E) == FaceState::Open);
    CHECK(run.face({0, -1}, S) == FaceState::Open);
    CHECK(run.attachable({-1, -1}));        // site 3: two corner faces
    CHECK_FALSE(run.attachable({-2, -1}));  // site 2: locked
    CHECK(run.refusal({-2, -1}) ==
          "the block at (-2, 0) refuses: its south face, toward (-2, -1), is closed (Alg 2 "
          "grants attachment only at open or corner faces)");
  }
  SECTION("attaching at site 2 locks site 4 for good") {
    // The lock from (-2, 0) runs east over sites 3 and 4; the corner message then reopens only
    // site 3, next to the new block.
    run.attach({-2, -1});
    CHECK(run.face({-1, 0}, S) == FaceState::Corner);
    CHECK(run.face({0, 0}, S) == FaceState::Closed);
    CHECK_FALSE(run.attachable({0, -1}));
    CHECK(run.attachable({-1, -1}));
  }
}

TEST_CASE("alg2: exact state counts of tiny designs") {
  SECTION("2 x 2 square, marker at a corner") {
    // Marker m = (0,0), a = (1,0), b = (0,1), c = (1,1). m's east and north faces are open.
    // {m} -> a, b. {m,a}: a's north face is f(m's north) = open and m's north stays open (the
    // lock from m's east face runs along m's column, where there are no blocks): -> b, c.
    // {m,b} -> a, c likewise. {m,a,c}: c came through a's open north face, whose lock closed m's
    // north face, and the corner message reopened it (b is design and empty): -> b. So every
    // P is reachable and permits what `row` permits: states {m}, {m,a}, {m,b}, {m,a,b},
    // {m,a,c}, {m,b,c}, S = 7; transitions 2 + 2 + 2 + 1 + 1 + 1 = 9, one protocol state per P.
    const auto v = verify(shape("##\nM#\n"), alg2RuleSet());
    CHECK(v.verdict == Verdict::Correct);
    CHECK(v.stats.states == 7);
    CHECK(v.stats.protocolStates == 7);
    CHECK(v.stats.transitions == 9);
  }
  SECTION("1 x 4 bar, marker at each cell") {
    // Along a bar every new block's side faces border design-empty sites (closed) and its far
    // end is the remaining face (open): alg2 permits every extension. The states are the
    // intervals [a, b] of 0..3 containing the marker m: (m + 1)(4 - m); transitions, one per
    // possible extension left (a > 0) or right (b < 3): 3, 7, 7, 3.
    const std::vector<std::string> bars = {"M###\n", "#M##\n", "##M#\n", "###M\n"};
    const std::uint64_t states[] = {4, 6, 6, 4}, transitions[] = {3, 7, 7, 3};
    for (std::size_t m = 0; m < 4; ++m) {
      INFO("marker at cell " << m);
      const auto v = verify(shape(bars[m]), alg2RuleSet());
      CHECK(v.verdict == Verdict::Correct);
      CHECK(v.stats.states == states[m]);
      CHECK(v.stats.transitions == transitions[m]);
    }
  }
}

TEST_CASE("alg2 read literally dead-ends on the L-tromino after one attachment") {
  // ## / M. : the marker's east face is closed because (1, 0) is not in the design. The block
  // attached north of it takes f(closed) = closed on its east face, although (1, 1) is a design
  // site whose column is empty, and no other block borders (1, 1).
  const auto design = shape("##\nM.\n");
  {
    ProtocolRun run(design, alg2RuleSet());
    run.attach({0, 1});
    CHECK(run.face({0, 1}, E) == FaceState::Closed);
    CHECK(run.attachableCount() == 0);
    CHECK(run.refusal({1, 1}) ==
          "the block at (0, 1) refuses: its east face, toward (1, 1), is closed (Alg 2 grants "
          "attachment only at open or corner faces)");
  }
  const auto v = verify(design, alg2RuleSet());
  CHECK(v.verdict == Verdict::Counterexample);
  REQUIRE(v.counterexample);
  CHECK(v.counterexample->kind == Property::DeadEnd);
  CHECK(v.counterexample->trace == cells({{0, 1}}));
  CHECK(v.counterexample->cells() == cells({{1, 1}}));
  CHECK(v.stats.states == 2);
  CHECK(v.stats.transitions == 1);

  // The same from the other end; from the corner cell the literal protocol finishes.
  const auto otherEnd = verify(shape("#M\n#.\n"), alg2RuleSet());
  REQUIRE(otherEnd.counterexample);
  CHECK(otherEnd.counterexample->kind == Property::DeadEnd);
  CHECK(otherEnd.counterexample->trace == cells({{-1, 0}}));
  // Marker at the corner: {m} -> (1,0), (0,-1); each then the other: 4 states, 4 transitions.
  const auto corner = verify(shape("M#\n#.\n"), alg2RuleSet());
  CHECK(corner.verdict == Verdict::Correct);
  CHECK(corner.stats.states == 4);
  CHECK(corner.stats.transitions == 4);

  // alg2-fixed: the new block's east face starts open. {m} -> (0,1) -> (1,1): 3 states.
  ProtocolRun fixed(design, alg2FixedRuleSet());
  fixed.attach({0, 1});
  CHECK(fixed.face({0, 1}, E) == FaceState::Open);
  const auto f = verify(design, alg2FixedRuleSet());
  CHECK(f.verdict == Verdict::Correct);
  CHECK(f.stats.states == 3);
  CHECK(f.stats.transitions == 2);
}

TEST_CASE("alg2 read literally dead-ends on the demo T, where the stem meets the top rows") {
  // shapes/default.shape, marker at the foot of the stem. The stem's west and east faces border
  // design-empty sites, so every block above it copies closed onto the faces toward the arms.
  const auto design =
      geometry::readShapeFile(std::string(CAIRN_SOURCE_DIR) + "/shapes/default.shape");
  const auto v = verify(design, alg2RuleSet());
  REQUIRE(v.counterexample);
  CHECK(v.counterexample->kind == Property::DeadEnd);
  CHECK(v.counterexample->trace == cells({{0, 1}, {1, 1}, {1, 2}, {1, 3}, {0, 2}, {0, 3}, {1, 0}}));
  CHECK(v.counterexample->cells() ==
        cells({{-2, 2}, {-1, 2}, {2, 2}, {3, 2}, {-2, 3}, {-1, 3}, {2, 3}, {3, 3}}));
  CHECK(v.stats.states == 78);
  CHECK(v.stats.protocolStates == 86);

  ProtocolRun run(design, alg2RuleSet());
  for (Cell c : v.counterexample->trace) run.attach(c);
  CHECK(run.refusal({-1, 2}) ==
        "the block at (0, 2) refuses: its west face, toward (-1, 2), is closed (Alg 2 grants "
        "attachment only at open or corner faces)");
  CHECK(verify(design, alg2FixedRuleSet()).verdict == Verdict::Correct);
}

TEST_CASE("alg2 read literally never blocks or traps a site: its failures are dead ends") {
  // Every reachable state, explored to the end, on the gap designs of the library.
  for (const std::string name : {"default.shape", "paper/fig5.shape", "paper/fig5-row-gap.shape"}) {
    const auto design = geometry::readShapeFile(std::string(CAIRN_SOURCE_DIR) + "/shapes/" + name);
    for (Cell m : design.cells()) {
      INFO(name << " with the marker at " << geometry::toString(m));
      const auto v = verify(design.withMarkerAt(m), alg2RuleSet(), /*exploreAll=*/true);
      CHECK(v.stats.violations[static_cast<int>(Property::Blocked)] == 0);
      CHECK(v.stats.violations[static_cast<int>(Property::Trapped)] == 0);
    }
  }
  const auto fig5 = verify(
      geometry::readShapeFile(std::string(CAIRN_SOURCE_DIR) + "/shapes/paper/fig5-row-gap.shape"),
      alg2RuleSet(), true);
  CHECK(fig5.verdict == Verdict::Counterexample);
  CHECK(fig5.stats.violations[static_cast<int>(Property::DeadEnd)] > 0);
}

TEST_CASE("alg2, alg2-fixed and row agree exactly on squares up to 5 x 5, every marker") {
  // Squares have no deliberate gaps, so the literal protocol's flaw never shows.
  for (int n = 2; n <= 5; ++n)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        INFO(n << " x " << n << " with the marker at (" << x << ", " << y << ")");
        const auto design = shape(square(n, {x, y}));
        const auto row = verify(design, rowRuleSet());
        REQUIRE(row.verdict == Verdict::Correct);
        for (const RuleSetInfo& info : {alg2RuleSet(), alg2FixedRuleSet()}) {
          const auto v = verify(design, info);
          CHECK(v.verdict == Verdict::Correct);
          CHECK(v.stats.states == row.stats.states);
          CHECK(v.stats.protocolStates == row.stats.states);
          CHECK(v.stats.transitions == row.stats.transitions);
        }
      }
}

TEST_CASE("alg2-fixed is correct and equals row on the library's valid designs, every marker") {
  // At most 30 cells for every marker (the 6 x 6 squares, 36 cells, are recorded in
  // docs/rules-alg1-alg2.md instead: 25 s each). Where alg2 read literally fails it is a dead end.
  const auto shapes = test::validLibraryShapes("shapes", 30);
  REQUIRE(shapes.size() >= 30);
  std::size_t literalFailures = 0, runs = 0;
  for (const auto& [name, design] : shapes)
    for (Cell m : design.cells()) {
      INFO(name << " with the marker at " << geometry::toString(m));
      const auto d = design.withMarkerAt(m);
      const auto row = verify(d, rowRuleSet());
      const auto fixed = verify(d, alg2FixedRuleSet());
      CHECK(fixed.verdict == Verdict::Correct);
      CHECK(fixed.stats.states == row.stats.states);
      CHECK(fixed.stats.transitions == row.stats.transitions);
      const auto literal = verify(d, alg2RuleSet());
      if (literal.counterexample) {
        ++literalFailures;
        CHECK(literal.counterexample->kind == Property::DeadEnd);
      }
      ++runs;
    }
  CHECK(literalFailures > 0);
  CHECK(literalFailures < runs);
}
