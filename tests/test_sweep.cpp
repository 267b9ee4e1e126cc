// `cairn sweep`: the polyomino enumeration against OEIS, the symmetry each rule set is
// claimed to have, the light search against the layered one, marker classes against every raw
// marker, sweep verdicts against single `cairn verify` runs, and an interrupted sweep resumed to
// the table of an uninterrupted one.

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "geometry/Polyominoes.h"
#include "geometry/ShapeParser.h"
#include "geometry/ShapeWriter.h"
#include "geometry/SquareSymmetry.h"
#include "tests/CliRunner.h"
#include "tests/JsonMasks.h"
#include "verifier/Communicator.h"
#include "verifier/CompactSearch.h"
#include "verifier/Explorer.h"
#include "verifier/Sweep.h"

using cairn::geometry::Cell;
using cairn::geometry::HoleClass;
using cairn::geometry::Symmetry;
using cairn::test::runCairn;
using namespace cairn::verifier;
namespace fs = std::filesystem;

namespace {

std::vector<std::vector<Cell>> freePolyominoes(int n, HoleClass holes) {
  std::vector<std::vector<Cell>> all;
  cairn::geometry::forEachFreePolyomino(n, holes,
                                        [&](const std::vector<Cell>& c) { all.push_back(c); });
  return all;
}

// The least of the eight normalized images: a canonical form written independently of the
// enumerator's (which orders by row masks).
std::vector<Cell> canonical(const std::vector<Cell>& cells) {
  std::vector<Cell> best;
  for (Symmetry s : cairn::geometry::kSymmetries) {
    auto t = cairn::geometry::transformed(cells, s);
    if (best.empty() || t < best) best = t;
  }
  return best;
}

// Two sweeps' rows for one size agree in everything but the time fields.
void checkSameRow(const SweepRow& a, const SweepRow& b) {
  CHECK(a.designs == b.designs);
  CHECK(a.markers == b.markers);
  CHECK(a.states == b.states);
  CHECK(a.transitions == b.transitions);
  CHECK(a.counterexamples == b.counterexamples);
  CHECK(a.failingDesigns == b.failingDesigns);
  CHECK(a.firstFailingDesign == b.firstFailingDesign);
}

Verification verifyCompact(const cairn::geometry::ShapeMap& shape, const SweepRules& rules) {
  const auto rs = rules.info->make(shape, rules.variant);
  SearchOptions o;
  o.threads = 1;
  return exploreCompact(shape, *rs, rules.label(), o);
}

// What must agree between a configuration and its image under a symmetry of the rule set.
struct Summary {
  std::uint64_t states, protocolStates, transitions;
  std::array<std::uint64_t, 3> violations;
  Verdict verdict;
  std::size_t traceLength;
  int kind;
  friend bool operator==(const Summary&, const Summary&) = default;
};
Summary summary(const Verification& v) {
  return {v.stats.states,
          v.stats.protocolStates,
          v.stats.transitions,
          v.stats.violations,
          v.verdict,
          v.counterexample ? v.counterexample->trace.size() : 0,
          v.counterexample ? static_cast<int>(v.counterexample->kind) : -1};
}

// `design` (marker-relative) turned by s about the marker.
cairn::geometry::ShapeMap turned(const cairn::geometry::ShapeMap& design, Symmetry s) {
  std::vector<Cell> cells;
  for (Cell c : design.cells()) cells.push_back(s.apply(c));
  cairn::geometry::ShapeHeader h = design.header();
  if (h.markerEdge) h.markerEdge = s.apply(*h.markerEdge);
  return cairn::geometry::ShapeMap(cells, h);
}

std::string tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("cairn_sweep_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

using cairn::test::withoutSeconds;

// The table without its last column (seconds).
std::string withoutTimes(const std::string& table) {
  std::istringstream in(table);
  std::string out;
  for (std::string line; std::getline(in, line);)
    out += line.substr(0, line.find_last_not_of(' ', line.find_last_of(' '))) + "\n";
  return out;
}

}  // namespace

// ---- the enumeration ----------------------------------------------------------------------------

TEST_CASE("free polyominoes: A000104 hole-free and A000105 in all, up to 10 cells") {
  const std::vector<std::size_t> a000104 = {1, 1, 2, 5, 12, 35, 107, 363, 1248, 4460};
  const std::vector<std::size_t> a000105 = {1, 1, 2, 5, 12, 35, 108, 369, 1285, 4655};
  for (int n = 1; n <= 10; ++n) {
    INFO(n << " cells");
    const std::size_t free = freePolyominoes(n, HoleClass::HoleFree).size();
    const std::size_t holed = freePolyominoes(n, HoleClass::WithHoles).size();
    const std::size_t all = freePolyominoes(n, HoleClass::All).size();
    CHECK(free == a000104[n - 1]);
    CHECK(all == a000105[n - 1]);
    CHECK(holed == all - free);
    CHECK(cairn::geometry::FreePolyominoes(n, HoleClass::HoleFree).size() == free);
  }
}

TEST_CASE("free polyominoes: each class once, connected, normalized, and they cover the fixed ones") {
  // A001168: fixed polyominoes (up to translation only).
  const std::vector<std::size_t> a001168 = {1, 2, 6, 19, 63, 216, 760, 2725, 9910};
  for (int n = 1; n <= 9; ++n) {
    INFO(n << " cells");
    std::set<std::vector<Cell>> classes;
    std::size_t fixed = 0;
    const auto holedList = freePolyominoes(n, HoleClass::WithHoles);
    const std::set<std::vector<Cell>> holed(holedList.begin(), holedList.end());
    for (const auto& p : freePolyominoes(n, HoleClass::All)) {
      REQUIRE(p.size() == static_cast<std::size_t>(n));
      CHECK(p == cairn::geometry::normalized(p));
      CHECK(classes.insert(canonical(p)).second);
      CHECK(cairn::geometry::hasHole(p) == (holed.count(p) == 1));
      fixed += 8 / cairn::geometry::stabilizer(p).size();
      // 4-connected
      std::set<Cell> seen{p.front()}, in(p.begin(), p.end());
      std::vector<Cell> stack{p.front()};
      while (!stack.empty()) {
        const Cell c = stack.back();
        stack.pop_back();
        for (auto d : cairn::geometry::kDirections) {
          const Cell nb = cairn::geometry::neighbour(c, d);
          if (in.count(nb) && seen.insert(nb).second) stack.push_back(nb);
        }
      }
      CHECK(seen.size() == p.size());
    }
    CHECK(fixed == a001168[n - 1]);
  }
}

TEST_CASE("the smallest polyomino with a hole has 7 cells and its hole is the one empty cell") {
  const auto holed = freePolyominoes(7, HoleClass::WithHoles);
  REQUIRE(holed.size() == 1);
  const std::vector<Cell> expected = {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {2, 1}, {0, 2}, {1, 2}};
  CHECK(canonical(holed[0]) == canonical(expected));
  CHECK(cairn::geometry::hasHole(holed[0]));
  CHECK_FALSE(cairn::geometry::hasHole({{0, 0}, {1, 0}, {1, 1}, {2, 1}}));
  // A diagonal gap does not connect (SPEC §2).
  CHECK(cairn::geometry::hasHole(
      {{1, 0}, {0, 1}, {2, 1}, {1, 2}, {0, 0}, {2, 2}, {2, 0}, {0, 2}} /* a ring of 8 */));
}

TEST_CASE("square symmetries: a group of eight acting on cells and faces") {
  using cairn::geometry::Direction;
  for (Symmetry a : cairn::geometry::kSymmetries) {
    CHECK((a * a.inverse()).index() == 0);
    for (Symmetry b : cairn::geometry::kSymmetries)
      for (Cell c : {Cell{2, 5}, Cell{-3, 1}}) CHECK((a * b).apply(c) == a.apply(b.apply(c)));
    for (Direction d : cairn::geometry::kDirections)
      CHECK(cairn::geometry::neighbour({0, 0}, a.apply(d)) ==
            a.apply(cairn::geometry::neighbour({0, 0}, d)));
  }
  CHECK(Symmetry(1).apply(Cell{1, 0}) == Cell{0, 1});  // counterclockwise
  CHECK(Symmetry(4).apply(Cell{1, 2}) == Cell{-1, 2});
  CHECK(cairn::geometry::stabilizer({{0, 0}, {1, 0}, {0, 1}, {1, 1}}).size() == 8);
  CHECK(cairn::geometry::stabilizer({{0, 0}, {1, 0}, {2, 0}, {1, 1}}).size() == 2);  // T
  CHECK(cairn::geometry::stabilizer({{0, 0}, {1, 0}, {1, 1}, {2, 1}}).size() == 2);  // S: 180
}

// ---- symmetry of the rule sets -------------------------------------------------------------------

TEST_CASE("rule sets are invariant under the symmetries the sweep relies on, up to 7 cells") {
  // Every design of up to 7 cells (with holes too), every marker (and marker edge for 1A), every
  // symmetry the sweep treats as invariant: the same counts, verdict and counterexample length.
  for (const char* token : {"physical", "row", "alg2", "alg2-fixed", "alg1:1B", "alg1:1A"}) {
    const SweepRules rules = parseSweepRules(token);
    const auto group = invariantSymmetries(rules);
    CHECK(group.size() == (rules.info->name == "alg1" ? 4u : 8u));
    std::size_t checked = 0;
    for (int n = 1; n <= 7; ++n)
      for (const auto& design : freePolyominoes(n, HoleClass::All)) {
        // Every orientation of the design, every position, against its images.
        for (Symmetry o : cairn::geometry::kSymmetries) {
          SweepCase c{o, 0, std::nullopt, 1};
          for (std::uint32_t m = 0; m < design.size(); ++m) {
            c.markerIndex = m;
            std::vector<std::optional<cairn::geometry::Direction>> edges{std::nullopt};
            if (rules.perEdge()) {
              edges.clear();
              for (auto d : cairn::geometry::kDirections)
                if (std::find(design.begin(), design.end(),
                              cairn::geometry::neighbour(design[m], d)) == design.end())
                  edges.push_back(d);
            }
            for (auto e : edges) {
              c.edge = e;
              const auto shape = caseShape(design, c);
              const Summary base = summary(verifyCompact(shape, rules));
              for (Symmetry g : group) {
                INFO(token << " design " << cairn::geometry::writeShape(shape) << " under "
                           << toString(g));
                CHECK(summary(verifyCompact(turned(shape, g), rules)) == base);
                ++checked;
              }
            }
          }
          if (n > 5) break;  // one orientation is enough for the larger ones
        }
      }
    CHECK(checked > 1000);
  }
}

TEST_CASE("alg1 is not invariant under reflections, so the sweep checks both mirror images") {
  // Somewhere among the small designs a mirror image verifies differently under alg1 1B (a
  // P-pentomino: 9 states one way, 10 the other). Under 1A, whose
  // state space is a single chain, no verdict differs on the designs checked so far, but the
  // robots' walk is no more symmetric, so the sweep checks both images there too.
  for (const char* token : {"alg1:1B"}) {
    const SweepRules rules = parseSweepRules(token);
    bool differs = false;
    for (int n = 3; n <= 7 && !differs; ++n)
      for (const auto& design : freePolyominoes(n, HoleClass::HoleFree)) {
        for (std::uint32_t m = 0; m < design.size() && !differs; ++m) {
          SweepCase c{Symmetry(0), m, std::nullopt, 1};
          if (rules.perEdge()) {
            for (auto d : cairn::geometry::kDirections)
              if (std::find(design.begin(), design.end(),
                            cairn::geometry::neighbour(design[m], d)) == design.end())
                c.edge = d;
            if (!c.edge) continue;
          }
          const auto shape = caseShape(design, c);
          differs = summary(verifyCompact(shape, rules)) !=
                    summary(verifyCompact(turned(shape, Symmetry(4)), rules));
        }
        if (differs) break;
      }
    CHECK(differs);
  }
}

// ---- the light search and the classes of markers ------------------------------------------------

TEST_CASE("exploreCompact gives explore's counts, verdict and counterexample, up to 8 cells") {
  SearchOptions one;
  one.threads = 1;
  SearchOptions all = one;
  all.exploreAll = true;
  for (const char* token : {"adjacent", "physical", "row", "alg2", "alg2-fixed", "alg1:1B"}) {
    const SweepRules rules = parseSweepRules(token);
    for (int n = 1; n <= 8; ++n) {
      const auto designs = freePolyominoes(n, n <= 7 ? HoleClass::All : HoleClass::HoleFree);
      for (std::size_t i = 0; i < designs.size(); i += (n <= 6 ? 1 : 7)) {
        for (std::uint32_t m = 0; m < designs[i].size(); ++m) {
          const auto shape = caseShape(designs[i], {Symmetry(0), m, std::nullopt, 1});
          const auto rs = rules.info->make(shape, rules.variant);
          for (const SearchOptions* o : {&one, &all}) {
            const Verification a = explore(shape, *rs, token, *o);
            const Verification b = exploreCompact(shape, *rs, token, *o);
            INFO(token << (o->exploreAll ? " --explore-all" : "") << "\n"
                       << cairn::geometry::writeShape(shape));
            REQUIRE(a.verdict == b.verdict);
            CHECK(a.stats.states == b.stats.states);
            CHECK(a.stats.protocolStates == b.stats.protocolStates);
            CHECK(a.stats.transitions == b.stats.transitions);
            CHECK(a.stats.violations == b.stats.violations);
            CHECK(a.stats.layerStates == b.stats.layerStates);
            CHECK(a.stats.layers == b.stats.layers);
            if (a.counterexample) {
              CHECK(a.counterexample->kind == b.counterexample->kind);
              CHECK(a.counterexample->trace == b.counterexample->trace);
              CHECK(a.counterexample->structure == b.counterexample->structure);
            }
          }
        }
      }
    }
  }
}

TEST_CASE("exploreCompact honours --max-states") {
  const auto design = caseShape(freePolyominoes(8, HoleClass::HoleFree).back(), SweepCase{});
  const auto rs = parseSweepRules("row").info->make(design, "");
  SearchOptions o;
  o.maxStates = 5;
  const Verification v = exploreCompact(design, *rs, "row", o);
  CHECK(v.verdict == Verdict::Incomplete);
  CHECK(v.stats.limit == Limit::States);
  CHECK(v.stats.states <= 5);
}

TEST_CASE("marker classes: the plus pentomino has two, standing for its five cells") {
  const std::vector<Cell> plus = {{1, 0}, {0, 1}, {1, 1}, {2, 1}, {1, 2}};
  const SweepRules row = parseSweepRules("row");
  const SweepCases cases = sweepCases(plus, invariantSymmetries(row), false);
  REQUIRE(cases.cases.size() == 2);
  CHECK(cases.raw == 5);
  CHECK(cases.orientations == 1);
  std::multiset<std::uint32_t> weights;
  for (const auto& c : cases.cases) weights.insert(c.weight);
  CHECK(weights == std::multiset<std::uint32_t>{1, 4});
  // For 1A every free face of the marker is an edge: the centre has none, each arm three.
  const SweepCases edges = sweepCases(plus, invariantSymmetries(parseSweepRules("alg1:1A")), true);
  CHECK(edges.raw == 12);
  // Rotations only: an arm's three faces are the two side faces (mirror images, so two classes)
  // and the tip.
  CHECK(edges.cases.size() == 3);
  // A chiral design (the S tetromino) under alg1: both mirror images, 2 x 4 raw positions.
  const SweepCases s = sweepCases({{0, 0}, {1, 0}, {1, 1}, {2, 1}},
                                  invariantSymmetries(parseSweepRules("alg1:1B")), false);
  CHECK(s.orientations == 2);
  CHECK(s.raw == 8);
  CHECK(s.cases.size() == 4);  // the half-turn pairs the cells in each image
}

TEST_CASE("marker classes: every raw marker verifies as its class representative, up to 8 cells") {
  // For every design with a symmetry (and, under alg1, every chiral one too), every orientation
  // and every raw marker position: its verification summary equals that of the class
  // representative covering it, and the weights add up to the raw positions.
  for (const char* token : {"physical", "row", "alg2", "alg1:1B", "alg1:1A"}) {
    const SweepRules rules = parseSweepRules(token);
    const auto group = invariantSymmetries(rules);
    std::size_t symmetric = 0;
    for (int n = 1; n <= 8; ++n)
      for (const auto& design : freePolyominoes(n, HoleClass::All)) {
        const bool hasSymmetry = cairn::geometry::stabilizer(design).size() > 1;
        if (!hasSymmetry && group.size() == 8) continue;
        if (!hasSymmetry && n > 6) continue;
        symmetric += hasSymmetry;
        const SweepCases cases = sweepCases(design, group, rules.perEdge());
        std::map<std::string, Summary> byConfiguration;  // canonical text of a configuration
        const auto key = [&](const cairn::geometry::ShapeMap& s) {
          // The configuration up to the rule set's symmetries: the least text over the group.
          std::string best;
          for (Symmetry g : group) {
            const std::string t = cairn::geometry::writeShape(turned(s, g));
            if (best.empty() || t < best) best = t;
          }
          return best;
        };
        std::uint32_t weights = 0;
        for (const auto& c : cases.cases) {
          byConfiguration[key(caseShape(design, c))] = summary(verifyCompact(caseShape(design, c), rules));
          weights += c.weight;
        }
        CHECK(byConfiguration.size() == cases.cases.size());  // no two representatives equivalent
        // Every raw configuration: all 8 orientations, each marker (and free face).
        std::set<std::string> raw;
        for (Symmetry o : cairn::geometry::kSymmetries)
          for (std::uint32_t m = 0; m < design.size(); ++m)
            for (int e = -1; e < 4; ++e) {
              SweepCase c{o, m, std::nullopt, 1};
              if (rules.perEdge() != (e >= 0)) continue;
              if (e >= 0) {
                c.edge = static_cast<cairn::geometry::Direction>(e);
                if (std::find(design.begin(), design.end(),
                              cairn::geometry::neighbour(design[m], *c.edge)) != design.end())
                  continue;
              }
              const auto shape = caseShape(design, c);
              const std::string k = key(shape);
              raw.insert(cairn::geometry::writeShape(shape));
              const auto it = byConfiguration.find(k);
              INFO(token << "\n" << cairn::geometry::writeShape(shape));
              REQUIRE(it != byConfiguration.end());
              CHECK(summary(verifyCompact(shape, rules)) == it->second);
            }
        CHECK(weights == cases.raw);
        // Raw positions: per orientation the rule set tells apart (1, or 2 for alg1), every cell
        // (every free face of every cell for 1A).
        std::size_t positions = design.size();
        if (rules.perEdge()) {
          positions = 0;
          for (Cell c : design)
            for (auto d : cairn::geometry::kDirections)
              positions += std::find(design.begin(), design.end(),
                                     cairn::geometry::neighbour(c, d)) == design.end();
        }
        const auto own = cairn::geometry::stabilizer(design);
        const bool chiral =
            std::none_of(own.begin(), own.end(), [](Symmetry g) { return !g.isRotation(); });
        CHECK(cases.orientations == (chiral && group.size() == 4 ? 2u : 1u));
        CHECK(cases.raw == cases.orientations * positions);
      }
    CHECK(symmetric > 10);
  }
}

// ---- the sweep ---------------------------------------------------------------------------------

TEST_CASE("sweep totals: designs, raw markers, and weights add up") {
  SweepOptions o;
  o.minCells = 1;
  o.maxCells = 7;
  o.rules = {parseSweepRules("row"), parseSweepRules("alg1:1B")};
  const SweepResult r = runSweep(o);
  REQUIRE(r.limit == Limit::None);
  const std::vector<std::uint64_t> a000104 = {1, 1, 2, 5, 12, 35, 107};
  // One-sided polyominoes (A000988), hole-free: what alg1 tells apart.
  const std::vector<std::uint64_t> oneSided = {1, 1, 2, 7, 18, 60, 195};
  for (int n = 1; n <= 7; ++n) {
    const SweepRow& row = r.state.rows[0][static_cast<std::size_t>(n - 1)];
    const SweepRow& alg1 = r.state.rows[1][static_cast<std::size_t>(n - 1)];
    CHECK(row.cells == n);
    CHECK(row.designs == a000104[static_cast<std::size_t>(n - 1)]);
    CHECK(row.complete());
    CHECK(row.markersRaw == row.designs * static_cast<std::uint64_t>(n));
    CHECK(row.markers <= row.markersRaw);
    CHECK(row.correct + row.counterexampleTotal() + row.incomplete == row.markers);
    CHECK(alg1.orientations == oneSided[static_cast<std::size_t>(n - 1)]);
    CHECK(alg1.markersRaw == alg1.orientations * static_cast<std::uint64_t>(n));
    CHECK(row.buildable <= row.designs);
  }
}

TEST_CASE("sweep results do not depend on the number of threads") {
  SweepOptions o;
  o.minCells = 6;
  o.maxCells = 8;
  o.rules = {parseSweepRules("physical"), parseSweepRules("alg2")};
  o.threads = 1;
  const SweepResult one = runSweep(o);
  o.threads = 3;
  const SweepResult three = runSweep(o);
  for (std::size_t r = 0; r < 2; ++r)
    for (std::size_t i = 0; i < 3; ++i) checkSameRow(one.state.rows[r][i], three.state.rows[r][i]);
}

TEST_CASE("sweep over a one-rank communicator is the sweep of one process") {
  SweepOptions o;
  o.minCells = 5;
  o.maxCells = 7;
  o.rules = {parseSweepRules("physical"), parseSweepRules("alg1:1A")};
  o.threads = 2;
  const SweepResult alone = runSweep(o);
  cairn::verifier::LocalCommunicator local;
  o.comm = &local;
  const SweepResult one = runSweep(o);
  REQUIRE(one.state.rows.size() == 2);
  std::uint64_t designs = 0;
  for (std::size_t r = 0; r < 2; ++r) {
    REQUIRE(one.state.rows[r].size() == 3);
    for (std::size_t i = 0; i < 3; ++i) {
      checkSameRow(alone.state.rows[r][i], one.state.rows[r][i]);
      if (r == 0) designs += one.state.rows[r][i].designs;
    }
  }
  CHECK(designs == 12 + 35 + 107);
  CHECK(one.distribution.ranks == 1);
  CHECK(one.distribution.designsByRank == std::vector<std::uint64_t>{designs});
  CHECK(one.distribution.bytesSent == 0);
  // A message to oneself waits until polled, in order.
  const std::vector<std::uint8_t> a = {1, 2}, b = {3};
  local.send(0, a);
  local.send(0, b);
  int from = -1;
  std::vector<std::uint8_t> got;
  REQUIRE(local.poll(from, got));
  CHECK(from == 0);
  CHECK(got == a);
  REQUIRE(local.poll(from, got));
  CHECK(got == b);
  CHECK(!local.poll(from, got));
}

TEST_CASE("sweep verdicts equal single `cairn verify` runs on a sample") {
  const std::string dir = tempDir("verify");
  std::size_t compared = 0, failing = 0;
  for (const char* token : {"physical", "row", "alg2", "alg1:1A", "alg1:1B"}) {
    const SweepRules rules = parseSweepRules(token);
    const auto designs = freePolyominoes(7, HoleClass::HoleFree);
    for (std::size_t i = 0; i < designs.size(); i += 13) {
      const DesignOutcome o = sweepDesign(designs[i], rules);
      const SweepCases cases = sweepCases(designs[i], invariantSymmetries(rules), rules.perEdge());
      REQUIRE(o.classes == cases.cases.size());
      std::size_t failures = 0;
      for (std::size_t k = 0; k < cases.cases.size(); k += 2) {
        const auto shape = caseShape(designs[i], cases.cases[k]);
        const std::string file = dir + "/d.shape";
        std::ofstream(file) << cairn::geometry::writeShape(shape);
        const auto r = runCairn("verify '" + file + "' --rules " + rules.info->name +
                                (rules.variant.empty() ? "" : " --variant " + rules.variant) +
                                " --json");
        INFO(token << "\n" << cairn::geometry::writeShape(shape) << r.err);
        REQUIRE((r.exitCode == 0 || r.exitCode == 1));
        const auto doc = nlohmann::json::parse(r.out);
        const Verification v = verifyCompact(shape, rules);
        CHECK(doc["verdict"] == std::string(toString(v.verdict)));
        CHECK(doc["states"] == v.stats.states);
        CHECK(doc["transitions"] == v.stats.transitions);
        // The sweep's record of this class.
        const auto it = std::find_if(o.failures.begin(), o.failures.end(), [&](const SweepFailure& f) {
          return f.where.orientation == cases.cases[k].orientation &&
                 f.where.markerIndex == cases.cases[k].markerIndex && f.where.edge == cases.cases[k].edge;
        });
        CHECK((it != o.failures.end()) == (r.exitCode == 1));
        if (it != o.failures.end()) {
          ++failures;
          CHECK(doc["counterexample"]["kind"] == std::string(toString(it->kind)));
          CHECK(doc["counterexample"]["trace"] == nlohmann::json(
                                                     [&] {
                                                       nlohmann::json a = nlohmann::json::array();
                                                       for (Cell c : it->trace) a.push_back({c.x, c.y});
                                                       return a;
                                                     }()));
        }
        ++compared;
      }
      failing += failures;
    }
  }
  CHECK(compared > 40);
  CHECK(failing > 5);
  fs::remove_all(dir);
}

TEST_CASE("cairn sweep: SPEC §4's document, exit codes, input errors") {
  auto r = runCairn("sweep --max-cells 5 --rules row --json");
  CHECK(r.exitCode == 0);
  auto doc = nlohmann::json::parse(r.out);
  CHECK(doc["rules"] == "row");
  REQUIRE(doc["sizes"].size() == 5);
  for (const char* k : {"cells", "designs", "markers", "counterexamples"})
    CHECK(doc["sizes"][4].contains(k));
  CHECK(doc["sizes"][4]["designs"] == 12);
  CHECK(doc["sizes"][4]["markers_raw"] == 60);
  CHECK(doc["complete"] == true);

  r = runCairn("sweep --max-cells 6 --min-cells 4 --rules row,alg2 --json");
  CHECK(r.exitCode == 1);  // alg2 fails already on small designs (docs/rules-alg1-alg2.md)
  doc = nlohmann::json::parse(r.out);
  REQUIRE(doc["sweeps"].size() == 2);
  CHECK(doc["sweeps"][1]["rules"] == "alg2");
  CHECK(doc["sweeps"][1]["sizes"].size() == 3);
  CHECK(doc["sweeps"][1]["sizes"][0]["cells"] == 4);
  CHECK(doc["sweeps"][1]["sizes"][2]["counterexamples"].get<int>() > 0);

  r = runCairn("sweep --max-cells 5 --rules row");
  CHECK(r.exitCode == 0);
  CHECK(r.out.find("rules") == 0);
  CHECK(r.out.find("\nrow ") != std::string::npos);

  CHECK(runCairn("sweep --max-cells 5 --rules nosuch").exitCode == 2);
  CHECK(runCairn("sweep --max-cells 5 --rules row --variant 1A").exitCode == 2);
  CHECK(runCairn("sweep --max-cells 5 --rules row:1A").exitCode == 2);
  CHECK(runCairn("sweep --max-cells 0 --rules row").exitCode == 2);
  CHECK(runCairn("sweep --max-cells 4 --min-cells 5 --rules row").exitCode == 2);
  CHECK(runCairn("sweep --rules row").exitCode == 2);
  r = runCairn("sweep --max-cells 6 --rules alg1 --variant 1A --json");
  CHECK((r.exitCode == 0 || r.exitCode == 1));
  CHECK(nlohmann::json::parse(r.out)["rules"] == "alg1:1A");
}

TEST_CASE("cairn sweep --out: failing designs replay to their counterexample; CSV and state") {
  const std::string dir = tempDir("out");
  const auto r = runCairn("sweep --max-cells 6 --rules physical,alg2 --out '" + dir + "' --json");
  REQUIRE(r.exitCode == 1);
  const auto doc = nlohmann::json::parse(r.out);
  CHECK(fs::exists(dir + "/sweep.csv"));
  CHECK(fs::exists(dir + "/sweep-state.json"));
  std::size_t shapes = 0;
  for (const char* rules : {"physical", "alg2"}) {
    std::uint64_t failing = 0;
    for (const auto& size : doc["sweeps"][std::string(rules) == "physical" ? 0 : 1]["sizes"])
      failing += size["failing_designs"].get<std::uint64_t>();
    std::uint64_t files = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir + "/" + rules)) {
      if (e.path().extension() != ".shape") continue;
      ++files;
      // The replay line in the comments reproduces the counterexample (exit 1).
      std::ifstream f(e.path());
      std::string line, replay;
      while (std::getline(f, line))
        if (line.rfind("; replay: cairn ", 0) == 0) replay = line.substr(16);
      REQUIRE(!replay.empty());
      CHECK_NOTHROW(cairn::geometry::readShapeFile(e.path().string()));
      if (shapes++ % 5 == 0) {
        const auto rr = runCairn(replay);
        INFO(replay << "\n" << rr.out << rr.err);
        CHECK(rr.exitCode == 1);
        CHECK(rr.out.find("violates") != std::string::npos);
      }
    }
    CHECK(files == failing);
    CHECK(files > 0);
  }
  fs::remove_all(dir);
}

TEST_CASE("cairn sweep: an interrupted sweep resumes to the uninterrupted table") {
  const std::string whole = tempDir("whole"), parts = tempDir("parts");
  const std::string command = "sweep --max-cells 9 --rules row,alg2,alg1:1A --json";
  const auto full = runCairn(command + " --out '" + whole + "'");
  REQUIRE(full.exitCode == 1);
  const auto fullTable = runCairn(command.substr(0, command.size() - 7) + " --out '" + whole + "'");
  // A run with a time limit stops (exit 3) and says how far it got; the same command again
  // continues from there, until it finishes. The limit grows a little with every restart: on a
  // loaded machine a fixed 0.05 s can be used up by start-up alone, and the loop would never end.
  int stops = 0;
  cairn::test::CliResult last;
  for (int i = 0; i < 400; ++i) {
    const double limit = 0.05 * (1.0 + i / 20.0);
    last = runCairn(command + " --out '" + parts + "' --time-limit " + std::to_string(limit));
    if (last.exitCode != 3) break;
    ++stops;
    CHECK(last.err.find("stopped by --time-limit at ") != std::string::npos);
    const auto doc = nlohmann::json::parse(last.out);
    CHECK(doc["complete"] == false);
    CHECK(doc["limit"] == "time");
  }
  CHECK(stops >= 2);
  REQUIRE(last.exitCode == 1);
  CHECK(withoutSeconds(nlohmann::json::parse(last.out)) ==
        withoutSeconds(nlohmann::json::parse(full.out)));
  // The text table, but for the time column, too.
  const auto partsTable = runCairn(command.substr(0, command.size() - 7) + " --out '" + parts + "'");
  CHECK(withoutTimes(partsTable.out) == withoutTimes(fullTable.out));
  // The same failing designs were written, with the same content.
  std::map<std::string, std::string> a, b;
  for (const auto& [root, files] : {std::pair{whole, &a}, std::pair{parts, &b}})
    for (const auto& e : fs::recursive_directory_iterator(root))
      if (e.path().extension() == ".shape") {
        std::string text = cairn::test::slurp(e.path().string());
        // The replay line names the file, hence the directory.
        text = std::regex_replace(text, std::regex(root), "DIR");
        (*files)[fs::relative(e.path(), root).string()] = text;
      }
  CHECK(a.size() > 10);
  CHECK(a == b);
  fs::remove_all(whole);
  fs::remove_all(parts);
}

TEST_CASE("cairn sweep: SIGINT stops it with exit 3, saying how far it got") {
  const std::string dir = tempDir("sigint");
  const std::string out = dir + "/stdout", err = dir + "/stderr";
  pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    const std::string outDir = dir + "/out";
    ::execl(CAIRN_BINARY, CAIRN_BINARY, "sweep", "--max-cells", "12", "--rules", "row",
            "--out", outDir.c_str(), "--json", static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 3);
  const std::string e = cairn::test::slurp(err);
  CHECK(e.find("interrupted at ") != std::string::npos);
  const auto doc = nlohmann::json::parse(cairn::test::slurp(out));
  CHECK(doc["limit"] == "interrupted");
  CHECK(fs::exists(dir + "/out/sweep-state.json"));
  fs::remove_all(dir);
}

TEST_CASE("cairn sweep --out --max-files: the first N failing designs per size, the rest counted") {
  const std::string all = tempDir("files-all"), capped = tempDir("files-capped"),
                    parts = tempDir("files-parts");
  const std::string command = "sweep --max-cells 7 --min-cells 5 --rules alg2,physical --json";
  const auto full = runCairn(command + " --out '" + all + "' --max-files 0");
  REQUIRE(full.exitCode == 1);
  const auto r = runCairn(command + " --out '" + capped + "' --max-files 3");
  REQUIRE(r.exitCode == 1);
  const auto doc = nlohmann::json::parse(r.out), fullDoc = nlohmann::json::parse(full.out);
  CHECK(doc["max_files"] == 3);
  CHECK(fullDoc["max_files"] == 0);
  std::size_t cut = 0;
  for (std::size_t s = 0; s < 2; ++s) {
    const std::string rules = doc["sweeps"][s]["rules"];
    for (const auto& size : doc["sweeps"][s]["sizes"]) {
      const auto failing = size["failing_designs"].get<std::uint64_t>();
      const std::uint64_t written = std::min<std::uint64_t>(failing, 3);
      CHECK(size["files_written"] == written);
      CHECK(size["files_not_written"] == failing - written);
      if (failing > written) {
        ++cut;
        const std::string line = "--out: " + rules + ", " + size["cells"].dump() + " cells: 3 of " +
                                 std::to_string(failing) + " failing designs written";
        CHECK(r.err.find(line) != std::string::npos);
      }
      // The files kept are the first of the uncapped run's, in enumeration order, unchanged.
      const std::string sub = "/" + rules + "/" + size["cells"].dump();
      std::vector<std::string> names, first;
      if (fs::exists(capped + sub))
        for (const auto& e : fs::directory_iterator(capped + sub))
          names.push_back(e.path().filename().string());
      if (fs::exists(all + sub))
        for (const auto& e : fs::directory_iterator(all + sub))
          first.push_back(e.path().filename().string());
      std::sort(names.begin(), names.end());
      std::sort(first.begin(), first.end());
      CHECK(first.size() == failing);
      first.resize(std::min<std::size_t>(first.size(), 3));
      CHECK(names == first);
    }
  }
  CHECK(cut >= 2);  // alg2 and physical fail on more than 3 designs of 7 cells
  // The CSV and the text table carry the counts too.
  const std::string csv = cairn::test::slurp(capped + "/sweep.csv");
  CHECK(csv.find(",files_written,files_not_written\n") != std::string::npos);
  const auto text = runCairn(command.substr(0, command.size() - 7) + " --out '" + capped +
                             "' --max-files 3");
  CHECK(text.out.find(" not written; --max-files 0 writes every one") != std::string::npos);
  // Interrupted and resumed under the cap: the same files; another cap on that directory is
  // refused.
  cairn::test::CliResult last;
  for (int i = 0; i < 400; ++i) {
    last = runCairn(command + " --out '" + parts + "' --max-files 3 --time-limit 0.02");
    if (last.exitCode != 3) break;
  }
  CHECK(last.exitCode == 1);
  std::set<std::string> a, b;
  for (const auto& [root, files] : {std::pair{capped, &a}, std::pair{parts, &b}})
    for (const auto& e : fs::recursive_directory_iterator(root))
      if (e.path().extension() == ".shape") files->insert(fs::relative(e.path(), root).string());
  CHECK(a == b);
  const auto refused = runCairn(command + " --out '" + parts + "' --max-files 5");
  CHECK(refused.exitCode == 2);
  CHECK(refused.err.find("--max-files 3") != std::string::npos);
  fs::remove_all(all);
  fs::remove_all(capped);
  fs::remove_all(parts);
}
