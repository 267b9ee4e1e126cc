// The explorer against a naive reference search written here from SPEC §3 (std::set of P, every
// rule and property evaluated cell by cell), on seeded random designs; the verdicts the issue asks
// for; limits, JSON and determinism through the API and the CLI.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <algorithm>
#include <array>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/ShapeMap.h"
#include "geometry/ShapeParser.h"
#include "tests/CliRunner.h"
#include "tests/RandomDesign.h"
#include "verifier/BlockPool.h"
#include "verifier/DesignMasks.h"
#include "verifier/Explorer.h"
#include "verifier/InlinedSearch.h"
#include "verifier/KeyCoding.h"
#include "verifier/LayeredSearch.h"
#include "verifier/ModelVerification.h"
#include "verifier/Replay.h"
#include "verifier/SearchEstimate.h"
#include "verifier/RuleSet.h"
#include "verifier/StructureModel.h"
#include "tests/ShapeLibrary.h"

using cairn::geometry::Cell;
using cairn::geometry::Direction;
using cairn::geometry::ShapeMap;
using cairn::test::runCairn;
using cairn::test::sourcePath;
using namespace cairn::verifier;

namespace {

// ---- the reference: SPEC §3 cell by cell ------------------------------------------------------

struct ReferenceResult {
  std::uint64_t states = 0, transitions = 0;
  std::array<std::uint64_t, 3> violations{};  // dead end, blocked, trapped
  std::vector<std::uint64_t> layerStates;
  int firstViolatingLayer = -1;
};

class Reference {
 public:
  Reference(const ShapeMap& d, std::string rule) : d_(d), rule_(std::move(rule)) {}

  ReferenceResult run() const {
    ReferenceResult r;
    std::set<std::vector<bool>> layer;
    std::vector<bool> start(d_.size(), false);
    start[static_cast<std::size_t>(d_.indexOf({0, 0}))] = true;
    layer.insert(start);
    for (int k = 0; !layer.empty(); ++k) {
      r.states += layer.size();
      r.layerStates.push_back(layer.size());
      std::set<std::vector<bool>> next;
      for (const auto& p : layer) {
        std::vector<Cell> sites;
        for (Cell c : d_.cells())
          if (attachable(p, c)) sites.push_back(c);
        r.transitions += sites.size();
        const bool full = std::find(p.begin(), p.end(), false) == p.end();
        const bool v[3] = {sites.empty() && !full, blocked(p), trapped(p)};
        for (int i = 0; i < 3; ++i) r.violations[i] += v[i];
        if ((v[0] || v[1] || v[2]) && r.firstViolatingLayer < 0) r.firstViolatingLayer = k;
        for (Cell c : sites) {
          auto q = p;
          q[static_cast<std::size_t>(d_.indexOf(c))] = true;
          next.insert(std::move(q));
        }
      }
      layer = std::move(next);
    }
    return r;
  }

 private:
  bool in(const std::vector<bool>& p, Cell c) const {
    const int i = d_.indexOf(c);
    return i >= 0 && p[static_cast<std::size_t>(i)];
  }
  bool lineEmpty(const std::vector<bool>& p, Cell c, Direction forward) const {
    for (Direction dir : {forward, cairn::geometry::opposite(forward)})
      for (Cell x = c; d_.contains(x); x = neighbour(x, dir))
        if (in(p, x)) return false;
    return true;
  }
  bool attachable(const std::vector<bool>& p, Cell c) const {
    if (!d_.contains(c) || in(p, c)) return false;
    const bool n = in(p, neighbour(c, Direction::North)), s = in(p, neighbour(c, Direction::South));
    const bool e = in(p, neighbour(c, Direction::East)), w = in(p, neighbour(c, Direction::West));
    if (!(n || s || e || w)) return false;
    if (rule_ == "adjacent") return true;
    if ((n && s) || (e && w)) return false;
    if (rule_ == "physical") return true;
    // row: every neighbour block agrees.
    if ((n || s) && !(lineEmpty(p, c, Direction::East) || e || w)) return false;
    if ((e || w) && !(lineEmpty(p, c, Direction::North) || n || s)) return false;
    return true;
  }
  bool blocked(const std::vector<bool>& p) const {
    for (Cell c : d_.cells())
      if (!in(p, c) &&
          ((in(p, neighbour(c, Direction::North)) && in(p, neighbour(c, Direction::South))) ||
           (in(p, neighbour(c, Direction::East)) && in(p, neighbour(c, Direction::West)))))
        return true;
    return false;
  }
  // Flood fill from outside the bounding box (grown by one) through every cell not in P.
  bool trapped(const std::vector<bool>& p) const {
    const auto& b = d_.bounds();
    const int w = b.width() + 2, h = b.height() + 2;
    std::vector<bool> seen(static_cast<std::size_t>(w) * h, false);
    auto idx = [&](Cell c) {
      return static_cast<std::size_t>(c.y - b.minY + 1) * w + (c.x - b.minX + 1);
    };
    std::vector<Cell> stack{{b.minX - 1, b.minY - 1}};
    seen[idx(stack[0])] = true;
    while (!stack.empty()) {
      const Cell c = stack.back();
      stack.pop_back();
      for (Direction dir : cairn::geometry::kDirections) {
        const Cell n = neighbour(c, dir);
        if (n.x < b.minX - 1 || n.x > b.maxX + 1 || n.y < b.minY - 1 || n.y > b.maxY + 1) continue;
        if (seen[idx(n)] || in(p, n)) continue;
        seen[idx(n)] = true;
        stack.push_back(n);
      }
    }
    for (Cell c : d_.cells())
      if (!in(p, c) && !seen[idx(c)]) return true;
    return false;
  }

  const ShapeMap& d_;
  std::string rule_;
};

// ---- helpers ------------------------------------------------------------------------------------

using cairn::test::randomDesign;

Verification verify(const ShapeMap& d, const std::string& rule, bool all, unsigned threads = 2) {
  const auto rules = ruleSetNamed(rule).make(d, "");
  SearchOptions o;
  o.exploreAll = all;
  o.threads = threads;
  return explore(d, *rules, rule, o);
}

// Two searches of one state space that must agree in everything but time and memory: counts,
// layer widths, violations, verdict and counterexample.
void checkSameVerification(const Verification& a, const Verification& b) {
  CHECK(a.stats.states == b.stats.states);
  CHECK(a.stats.transitions == b.stats.transitions);
  CHECK(a.stats.layerStates == b.stats.layerStates);
  CHECK(a.stats.violations == b.stats.violations);
  CHECK(a.verdict == b.verdict);
  REQUIRE(a.counterexample.has_value() == b.counterexample.has_value());
  if (a.counterexample) {
    CHECK(a.counterexample->kind == b.counterexample->kind);
    CHECK(a.counterexample->trace == b.counterexample->trace);
    CHECK(a.counterexample->structure == b.counterexample->structure);
  }
}

std::string describe(const ShapeMap& d) {
  std::ostringstream out;
  for (Cell c : d.cells()) out << toString(c) << " ";
  return out.str();
}


}  // namespace

// ---- exact agreement with the reference
// -----------------------------------------------------------

TEST_CASE("explorer counts equal the reference search on 20 seeded random designs") {
  std::mt19937 rng(20240601);
  int designs = 0, withViolations = 0;
  for (int i = 0; i < 20; ++i) {
    const ShapeMap d = randomDesign(rng, 4 + i % 11);
    ++designs;
    for (const char* rule : {"adjacent", "physical", "row"}) {
      INFO("design " << i << ": " << describe(d) << " rule " << rule);
      const ReferenceResult ref = Reference(d, rule).run();
      const Verification all = verify(d, rule, true);
      CHECK(all.stats.states == ref.states);
      CHECK(all.stats.protocolStates == ref.states);
      CHECK(all.stats.transitions == ref.transitions);
      CHECK(all.stats.violations == ref.violations);
      CHECK(all.stats.layerStates == ref.layerStates);
      CHECK((all.verdict == Verdict::Correct) == (ref.firstViolatingLayer < 0));
      // Stopping at the first violating layer: the counterexample has that many attachments and
      // replays, step by step, to a state with the named violation.
      const Verification first = verify(d, rule, false);
      if (ref.firstViolatingLayer < 0) {
        CHECK(first.verdict == Verdict::Correct);
        CHECK_FALSE(first.counterexample);
        continue;
      }
      ++withViolations;
      REQUIRE(first.counterexample);
      CHECK(first.verdict == Verdict::Counterexample);
      CHECK(static_cast<int>(first.counterexample->trace.size()) == ref.firstViolatingLayer);
      CHECK(first.stats.layers == static_cast<std::size_t>(ref.firstViolatingLayer) + 1);
      const auto rules = ruleSetNamed(rule).make(d, "");
      const ReplayResult r = replay(d, *rules, first.counterexample->trace);
      CHECK_FALSE(r.refused);
      bool named = false;
      for (const auto& v : r.violations) named = named || v.kind == first.counterexample->kind;
      CHECK(named);
    }
  }
  CHECK(designs == 20);
  CHECK(withViolations > 5);  // the sample exercises counterexamples, not only proofs
}

TEST_CASE("merging successors mid-layer (a tiny successor budget) changes no result") {
  // A budget of one block makes expansion pause and merge after almost every block of
  // successors, so each layer is built from many merges into the buckets' sorted sets.
  std::mt19937 rng(99);
  for (int i = 0; i < 6; ++i) {
    const ShapeMap d = randomDesign(rng, 10 + i);
    for (const char* rule : {"adjacent", "row"}) {
      INFO("design " << describe(d) << " rule " << rule);
      const auto rules = ruleSetNamed(rule).make(d, "");
      SearchOptions tiny;
      tiny.exploreAll = true;
      tiny.successorBudgetBytes = 1;
      const Verification a = explore(d, *rules, rule, tiny);
      const ReferenceResult ref = Reference(d, rule).run();
      CHECK(a.stats.states == ref.states);
      CHECK(a.stats.transitions == ref.transitions);
      CHECK(a.stats.violations == ref.violations);
      tiny.exploreAll = false;
      const Verification b = explore(d, *rules, rule, tiny);
      const Verification c = verify(d, rule, false);
      CHECK(b.stats.states == c.stats.states);
      CHECK(b.counterexample.has_value() == c.counterexample.has_value());
      if (b.counterexample && c.counterexample)
        CHECK(b.counterexample->trace == c.counterexample->trace);
    }
  }
  // And on a state space large enough for many merges per layer: the 6 x 6 square under row.
  const ShapeMap sq =
      cairn::geometry::readShapeFile(sourcePath("shapes/squares-centre/square-06.shape"));
  const auto row = ruleSetNamed("row").make(sq, "");
  SearchOptions small;
  small.successorBudgetBytes = 64 << 10;
  const Verification v = explore(sq, *row, "row", small);
  CHECK(v.verdict == Verdict::Correct);
  CHECK(v.stats.states == 709207);
  CHECK(v.stats.transitions == 4625175);
}

TEST_CASE("explorer counts equal the reference search on random designs with layers of thousands") {
  // Buckets of hundreds to thousands of keys: the deduplication's radix sort (one word, from 64
  // keys) with one to four digit passes, its result left in either of its two arrays, and the
  // table's output of what it adds in place of its drain. (A layer left unsorted changes no
  // count here: the mid-layer merges above see that.)
  std::mt19937 rng(4243);
  int withViolations = 0;
  for (int i = 0; i < 6; ++i) {
    const ShapeMap d = randomDesign(rng, 17 + i);
    for (const char* rule : {"adjacent", "row"}) {
      INFO("design " << describe(d) << " rule " << rule);
      const ReferenceResult ref = Reference(d, rule).run();
      std::optional<std::vector<Cell>> trace;
      for (unsigned threads : {1u, 2u}) {
        const Verification v = verify(d, rule, true, threads);
        CHECK(v.stats.states == ref.states);
        CHECK(v.stats.transitions == ref.transitions);
        CHECK(v.stats.violations == ref.violations);
        CHECK(v.stats.layerStates == ref.layerStates);
        const Verification first = verify(d, rule, false, threads);
        REQUIRE(first.counterexample.has_value() == (ref.firstViolatingLayer >= 0));
        if (!first.counterexample) continue;
        CHECK(static_cast<int>(first.counterexample->trace.size()) == ref.firstViolatingLayer);
        if (trace) CHECK(first.counterexample->trace == *trace);
        trace = first.counterexample->trace;
      }
      withViolations += trace.has_value();
    }
  }
  CHECK(withViolations >= 3);
}

TEST_CASE("a layer's blocks are reused while it is expanded, not held beside its successors") {
  // First touching memory costs more than writing it on the machines cairn runs on, so the
  // explorer hands each piece of a layer back to its pool once expanded, and the successors
  // written next take those blocks. One thread, so the pool's carving is the same every run:
  // 2,052,096 bytes (1,089,464 of them the stored layers) here; 2,576,384 when a layer's blocks
  // were kept until the end of its expansion.
  const ShapeMap sq =
      cairn::geometry::readShapeFile(sourcePath("shapes/squares-centre/square-06.shape"));
  const Verification v = verify(sq, "row", true, 1);
  CHECK(v.verdict == Verdict::Correct);
  CHECK(v.stats.states == 709207);
  CHECK(v.stats.peakMemoryBytes < 2300000);
}

TEST_CASE("the wide path (2 to 8 words) counts like the one-word path") {
  // A bar of n cells is a single row: every interval containing the marker is reachable, so
  // states = (m + 1)(n - m) for the marker at cell m, under every rule.
  for (auto [n, m] : {std::pair{70, 10}, {200, 150}, {300, 7}}) {
    std::vector<Cell> cells;
    for (int x = 0; x < n; ++x) cells.push_back({x - m, 0});
    const ShapeMap bar(cells);
    INFO("bar of " << n << ", marker at " << m << ", " << paddedWordsFor(bar.size()) << " words");
    for (const char* rule : {"adjacent", "row"}) {
      const Verification v = verify(bar, rule, true);
      CHECK(v.verdict == Verdict::Correct);
      CHECK(v.stats.states == static_cast<std::uint64_t>((m + 1) * (n - m)));
      CHECK(v.stats.transitions ==
            static_cast<std::uint64_t>(2 * (m + 1) * (n - m) - (m + 1) - (n - m)));
    }
  }
  // Two-dimensional designs past 64 cells against the reference: a 2 x 33 strip under row, and
  // the 70-cell outline of a 20 x 17 rectangle (a one-wide ring round a hole) under every rule.
  std::vector<Cell> strip;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 33; ++x) strip.push_back({x - 16, y});
  std::vector<Cell> ring;
  for (int y = 0; y < 17; ++y)
    for (int x = 0; x < 20; ++x)
      if (x == 0 || y == 0 || x == 19 || y == 16) ring.push_back({x - 7, y});
  REQUIRE(ring.size() == 70);
  const std::vector<std::pair<ShapeMap, const char*>> cases = {{ShapeMap(strip), "row"},
                                                               {ShapeMap(ring), "adjacent"},
                                                               {ShapeMap(ring), "physical"},
                                                               {ShapeMap(ring), "row"}};
  for (const auto& [d, rule] : cases) {
    INFO(d.size() << " cells, " << rule);
    REQUIRE(paddedWordsFor(d.size()) == 2);
    const ReferenceResult ref = Reference(d, rule).run();
    const Verification v = verify(d, rule, true);
    CHECK(v.stats.states == ref.states);
    CHECK(v.stats.transitions == ref.transitions);
    CHECK(v.stats.violations == ref.violations);
    CHECK(v.stats.layerStates == ref.layerStates);
  }
}

TEST_CASE("three-word keys count like four-word ones") {
  // Designs of 129-192 cells get keys of three words, not four. The same search instantiated
  // with four-word keys is the reference: every count must agree, under rules with and without
  // row knowledge and under alg1, whose contour walk reads the structure's words itself. (The
  // strip is left to `row`: the other two reach millions of states there.)
  std::vector<Cell> bar, strip;
  for (int x = 0; x < 150; ++x) bar.push_back({x - 40, 0});
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 66; ++x) strip.push_back({x - 20, y});
  const std::vector<std::pair<ShapeMap, std::vector<const char*>>> cases = {
      {ShapeMap(bar), {"adjacent", "row", "alg1"}}, {ShapeMap(strip), {"row"}}};
  for (const auto& [d, ruleNames] : cases) {
    REQUIRE(paddedWordsFor(d.size()) == 3);
    for (const char* rule : ruleNames) {
      INFO(d.size() << " cells, " << rule);
      const auto rules = ruleSetNamed(rule).make(d, "");
      SearchOptions o;
      o.exploreAll = true;
      const Verification v = explore(d, *rules, rule, o);
      const DesignMasks masks(d);
      const StructureModel<4> wide(masks, *rules);
      LayeredSearch<StructureModel<4>> search(wide, o);
      const SearchStats ref = search.run();
      CHECK(v.stats.states == ref.states);
      CHECK(v.stats.transitions == ref.transitions);
      CHECK(v.stats.layerStates == ref.layerStates);
      CHECK(v.stats.violations == ref.violations);
      if (d.size() == bar.size() && std::string(rule) != "alg1")
        CHECK(v.stats.states == 41u * 110u);
    }
  }
}

namespace {

// StructureModel without the optional site-set part of the model concept: the search takes the
// generic path, one emit() per successor through expand().
template <std::size_t K>
struct EmitOnly {
  static constexpr std::size_t kKeyWords = K;
  using Key = typename StructureModel<K>::Key;
  const StructureModel<K>& m;
  std::size_t structureWords() const { return m.structureWords(); }
  Key initial() const { return m.initial(); }
  template <class Emit>
  StateCheck expand(const Key& s, bool successors, Emit&& emit) const {
    return m.expand(s, successors, emit);
  }
  template <class F>
  void predecessors(const Key& s, F&& f) const {
    m.predecessors(s, f);
  }
};

template <std::size_t K>
void checkSiteLoop(const ShapeMap& d, const char* rule, bool all, unsigned threads) {
  INFO(d.size() << " cells, " << rule << (all ? ", explore-all" : "") << ", " << threads
                << " threads");
  const auto rules = ruleSetNamed(rule).make(d, "");
  const DesignMasks masks(d);
  const StructureModel<K> model(masks, *rules);
  REQUIRE(model.successorsBySite());
  const EmitOnly<K> generic{model};
  SearchOptions o;
  o.exploreAll = all;
  o.threads = threads;
  LayeredSearch<StructureModel<K>> bySite(model, o);
  LayeredSearch<EmitOnly<K>> byEmit(generic, o);
  const SearchStats a = bySite.run(), b = byEmit.run();
  CHECK(a.states == b.states);
  CHECK(a.transitions == b.transitions);
  CHECK(a.layerStates == b.layerStates);
  CHECK(a.violations == b.violations);
  CHECK(bySite.path() == byEmit.path());
}

}  // namespace

TEST_CASE("the search's own successor loop over the model's sites counts like expand()'s emit") {
  // One word (a square, and random designs with holes and violations, whose counterexamples
  // must be the same), and three words (a strip grown from one end, whose keys crowd into few
  // summary cells).
  const ShapeMap square =
      cairn::geometry::readShapeFile(sourcePath("shapes/squares-centre/square-06.shape"));
  checkSiteLoop<1>(square, "row", true, 2);
  std::mt19937 rng(4242);
  for (int i = 0; i < 6; ++i) {
    const ShapeMap d = randomDesign(rng, 12 + 3 * i);
    for (const char* rule : {"adjacent", "physical", "row"})
      for (bool all : {false, true}) checkSiteLoop<1>(d, rule, all, 1 + i % 2);
  }
  std::vector<Cell> strip;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 66; ++x) strip.push_back({x, y});
  REQUIRE(paddedWordsFor(strip.size()) == 3);
  checkSiteLoop<3>(ShapeMap(strip), "row", true, 2);
}

namespace {

template <std::size_t K>
void checkInlinedSearch(const ShapeMap& d, bool all, unsigned threads) {
  INFO(d.size() << " cells" << (all ? ", explore-all" : "") << ", " << threads << " threads");
  REQUIRE(paddedWordsFor(d.size()) == K);
  const auto rules = ruleSetNamed("row").make(d, "");
  const auto* inlined = dynamic_cast<const InlinedSearch*>(rules.get());
  REQUIRE(inlined != nullptr);
  const DesignMasks masks(d);
  SearchOptions o;
  o.exploreAll = all;
  o.threads = threads;
  o.maxStates = 300000;  // checked between layers: both searches stop at the same one
  const std::optional<Verification> own = inlined->verifyInlined(K, d, masks, o);
  REQUIRE(own.has_value());
  checkSameVerification(*own, verifyModel(d, masks, *rules, StructureModel<K>(masks, *rules), o));
}

}  // namespace

TEST_CASE("row's own search with its kernel inlined counts like the generic model") {
  // row carries its own search at one word (verifier/InlinedSearch.h); the generic
  // model, which calls the same kernel through SiteKernel, is the reference. Random designs
  // with holes and ragged rows stop at their first violation (same counterexample), are
  // explored to the end, or stop at the state limit; a square has no violation.
  const ShapeMap square =
      cairn::geometry::readShapeFile(sourcePath("shapes/squares-centre/square-05.shape"));
  checkInlinedSearch<1>(square, true, 2);
  std::mt19937 rng(2929);
  for (int i = 0; i < 8; ++i) {
    const ShapeMap d = randomDesign(rng, 10 + 3 * i);
    for (bool all : {false, true}) checkInlinedSearch<1>(d, all, 1 + i % 2);
  }
  for (int i = 0; i < 3; ++i) checkInlinedSearch<1>(randomDesign(rng, 40 + 10 * i), false, 2);
  // Wider designs are left to the generic path.
  std::vector<Cell> strip;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 36; ++x) strip.push_back({x, y});
  const ShapeMap wide(strip);
  const auto rules = ruleSetNamed("row").make(wide, "");
  const DesignMasks masks(wide);
  CHECK_FALSE(dynamic_cast<const InlinedSearch&>(*rules)
                  .verifyInlined(paddedWordsFor(wide.size()), wide, masks, SearchOptions{})
                  .has_value());
}

TEST_CASE("results do not depend on the number of threads, layers wide enough to share") {
  // The 6 x 6 square's middle layers hold tens of thousands of states: they are expanded and
  // merged by all threads, in claims that shrink towards each phase's end.
  const ShapeMap d =
      cairn::geometry::readShapeFile(sourcePath("shapes/squares-centre/square-06.shape"));
  const Verification one = verify(d, "row", true, 1);
  REQUIRE(*std::max_element(one.stats.layerStates.begin(), one.stats.layerStates.end()) > 20000);
  for (unsigned threads : {2u, 3u}) {
    INFO(threads << " threads");
    checkSameVerification(verify(d, "row", true, threads), one);
  }
}

TEST_CASE("results do not depend on the number of threads") {
  const ShapeMap d = cairn::geometry::readShapeFile(sourcePath("shapes/paper/square-05.shape"));
  for (const char* rule : {"physical", "row"})
    for (bool all : {false, true}) {
      INFO(rule << (all ? " explore-all" : ""));
      const Verification one = verify(d, rule, all, 1), two = verify(d, rule, all, 2),
                         three = verify(d, rule, all, 3);
      for (const Verification* v : {&two, &three}) checkSameVerification(*v, one);
    }
}

// ---- verdicts the issue asks for
// ----------------------------------------------------------------------

TEST_CASE("adjacent and physical have a blocked site after 4 attachments on the 3 x 3 square") {
  const ShapeMap centre =
      cairn::geometry::readShapeFile(sourcePath("shapes/squares-centre/square-03.shape"));
  for (const char* rule : {"adjacent", "physical"}) {
    INFO(rule);
    const Verification v = verify(centre, rule, false);
    REQUIRE(v.verdict == Verdict::Counterexample);
    REQUIRE(v.counterexample);
    CHECK(v.counterexample->kind == Property::Blocked);
    CHECK(v.counterexample->trace.size() == 4);
    CHECK(v.counterexample->cells().size() == 3);  // the site and its two opposite blocks
    CHECK(v.stats.layers == 5);
  }
}

TEST_CASE("row has no counterexample on any square up to 5 x 5 with any marker") {
  for (int n = 1; n <= 5; ++n) {
    std::vector<Cell> cells;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) cells.push_back({x, y});
    const ShapeMap square(cells);
    for (Cell m : square.cells()) {
      INFO(n << " x " << n << ", marker " << toString(m));
      const Verification v = verify(square.withMarkerAt(m), "row", false);
      CHECK(v.verdict == Verdict::Correct);
    }
  }
}

TEST_CASE("row is correct on every valid design of at most 40 cells in shapes/, every marker") {
  const auto shapes = cairn::test::validLibraryShapes("shapes", 40);
  CHECK(shapes.size() >= 20);
  BlockPool pool;  // shared, as `verify --all-markers` does
  std::size_t runs = 0;
  for (const auto& [file, d] : shapes) {
    for (Cell m : d.cells()) {
      const ShapeMap at = d.withMarkerAt(m);
      const auto rules = ruleSetNamed("row").make(at, "");
      SearchOptions o;
      o.pool = &pool;
      const Verification v = explore(at, *rules, "row", o);
      INFO(file << " marker " << toString(m));
      CHECK(v.verdict == Verdict::Correct);
      ++runs;
    }
  }
  CHECK(runs > 300);
}

TEST_CASE("library designs whose header names row's shortest counterexample give exactly it") {
  // `; row-counterexample: KIND STEPS` (shapes/README.md): explicit search finds a KIND violation
  // after STEPS attachments, no shorter one, and the trace replays to it.
  std::size_t checked = 0;
  for (const std::string& file : cairn::test::shapeFiles("shapes")) {
    const std::string expected =
        cairn::test::headerValue(cairn::test::slurp(file), "row-counterexample");
    if (expected.empty()) continue;
    INFO(file << ": " << expected);
    std::istringstream in(expected);
    std::string kind;
    std::size_t steps = 0;
    REQUIRE(in >> kind >> steps);
    const ShapeMap d = cairn::geometry::readShapeFile(file);
    const auto rules = ruleSetNamed("row").make(d, "");
    const Verification v = explore(d, *rules, "row", SearchOptions{});
    REQUIRE(v.verdict == Verdict::Counterexample);
    REQUIRE(v.counterexample);
    CHECK(std::string(toString(v.counterexample->kind)) == kind);
    CHECK(v.counterexample->trace.size() == steps);
    const ReplayResult r = replay(d, *rules, v.counterexample->trace);
    CHECK_FALSE(r.refused);
    CHECK_FALSE(r.violations.empty());
    ++checked;
  }
  CHECK(checked >= 1u);
}

// ---- rule sets with protocol state
// ------------------------------------------------------------------

namespace {

// A toy protocol: physical, except that two "horizontal-only" attachments (at sites whose only
// blocks in P lie east or west of them) may not follow each other. The protocol byte remembers
// whether the last attachment was one, so attachability depends on the order of attachment.
class AlternatingAxes final : public RuleSet {
 public:
  explicit AlternatingAxes(const ShapeMap& d) : d_(d), masks_(d) {}
  std::size_t protocolBytes() const override { return 1; }
  void initialProtocol(std::span<std::uint8_t> out) const override { out[0] = 0; }
  void attachable(CellSetView p, std::span<const std::uint8_t> protocol,
                  CellSetRef out) const override {
    for (auto& w : out.words) w = 0;
    for (std::size_t i = 0; i < d_.size(); ++i) {
      if (p.test(i) || !allowed(p, protocol[0], i)) continue;
      out.set(i);
    }
  }
  void attach(CellSetView p, std::span<const std::uint8_t>, std::size_t site,
              std::span<std::uint8_t> next) const override {
    next[0] = horizontalOnly(p, site) ? 1 : 2;
  }

  // Shared with the reference below.
  bool horizontalOnly(CellSetView p, std::size_t i) const {
    const Cell c = d_.cells()[i];
    return !(in(p, neighbour(c, Direction::North)) || in(p, neighbour(c, Direction::South)));
  }
  bool allowed(CellSetView p, std::uint8_t last, std::size_t i) const {
    const Cell c = d_.cells()[i];
    const bool n = in(p, neighbour(c, Direction::North)), s = in(p, neighbour(c, Direction::South));
    const bool e = in(p, neighbour(c, Direction::East)), w = in(p, neighbour(c, Direction::West));
    if (!(n || s || e || w) || (n && s) || (e && w)) return false;
    return !(last == 1 && horizontalOnly(p, i));
  }

 private:
  bool in(CellSetView p, Cell c) const {
    const int i = d_.indexOf(c);
    return i >= 0 && p.test(static_cast<std::size_t>(i));
  }
  ShapeMap d_;
  DesignMasks masks_;
};

}  // namespace

TEST_CASE("protocol state: counts and counterexamples of a toy order-dependent rule set") {
  std::mt19937 rng(7);
  for (int i = 0; i < 8; ++i) {
    const ShapeMap d = randomDesign(rng, 5 + i);
    const AlternatingAxes rules(d);
    INFO("design " << describe(d));
    // Reference: BFS over (P, last) pairs.
    std::set<std::pair<std::vector<Word>, std::uint8_t>> layer;
    std::vector<Word> start(paddedWordsFor(d.size()), 0);
    CellSetRef{start}.set(static_cast<std::size_t>(d.indexOf({0, 0})));
    layer.insert({start, 0});
    std::uint64_t states = 0, protocolStates = 0, transitions = 0, deadEnds = 0;
    while (!layer.empty()) {
      std::set<std::vector<Word>> distinct;
      std::set<std::pair<std::vector<Word>, std::uint8_t>> next;
      for (const auto& [p, last] : layer) {
        distinct.insert(p);
        std::size_t sites = 0;
        for (std::size_t c = 0; c < d.size(); ++c) {
          if (CellSetView{p}.test(c) || !rules.allowed(CellSetView{p}, last, c)) continue;
          ++sites;
          auto q = p;
          CellSetRef{q}.set(c);
          next.insert(
              {q, static_cast<std::uint8_t>(rules.horizontalOnly(CellSetView{p}, c) ? 1 : 2)});
        }
        transitions += sites;
        if (sites == 0 && CellSetView{p}.count() != d.size()) ++deadEnds;
      }
      states += distinct.size();
      protocolStates += layer.size();
      layer = std::move(next);
    }
    SearchOptions o;
    o.exploreAll = true;
    const Verification v = explore(d, rules, "toy", o);
    CHECK(v.protocol);
    CHECK(v.stats.states == states);
    CHECK(v.stats.protocolStates == protocolStates);
    CHECK(v.stats.transitions == transitions);
    CHECK(v.stats.violations[static_cast<int>(Property::DeadEnd)] == deadEnds);
    // A counterexample found with protocol state replays (replay tracks the protocol too).
    const Verification first = explore(d, rules, "toy", SearchOptions{});
    if (first.counterexample) {
      const ReplayResult r = replay(d, rules, first.counterexample->trace);
      CHECK_FALSE(r.refused);
      CHECK_FALSE(r.violations.empty());
    }
  }
}

// ---- limits and the command line
// ----------------------------------------------------------------------

TEST_CASE("limits end the search with incomplete and exit code 3") {
  auto r = runCairn("verify '" + sourcePath("shapes/squares-centre/square-05.shape") +
                    "' --rules row --max-states 10 --json");
  CHECK(r.exitCode == 3);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["verdict"] == "incomplete");
  CHECK(j["limit"] == "states");
  CHECK(j["limit_detail"]["option"] == "--max-states");
  // Layers 0 and 1 (the marker, then its 4 neighbours) fit; layer 2 would pass 10.
  CHECK(j["limit_detail"]["layer"] == 2);
  CHECK(j["states"] == 5);
  CHECK(j["counterexample"].is_null());

  r = runCairn("verify '" + sourcePath("shapes/squares-centre/square-05.shape") +
               "' --rules row --max-states 10");
  CHECK(r.exitCode == 3);
  CHECK(r.out.find("incomplete") != std::string::npos);
  CHECK(r.out.find("stopped by --max-states at layer 2 after 5 states") != std::string::npos);

  // row has no counterexample on squares, so only the limits can end these early. The engine is
  // pinned: `auto` proves the 12 x 12 square by induction, within 0.3 s on a fast machine, while
  // no machine searches its states explicitly in that time.
  r = runCairn("verify '" + sourcePath("shapes/squares-centre/square-09.shape") +
               "' --rules row --engine explicit --max-memory 2M --json");
  CHECK(r.exitCode == 3);
  CHECK(nlohmann::json::parse(r.out)["limit"] == "memory");

  r = runCairn("verify '" + sourcePath("shapes/squares-centre/square-12.shape") +
               "' --rules row --engine explicit --time-limit 0.3 --json");
  CHECK(r.exitCode == 3);
  CHECK(nlohmann::json::parse(r.out)["limit"] == "time");
  CHECK(nlohmann::json::parse(r.out)["engine"] == "explicit");

  r = runCairn("verify '" + sourcePath("shapes/paper/square-03.shape") +
               "' --rules row --max-memory 12X");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--max-memory: expected a positive size in bytes") != std::string::npos);
}

TEST_CASE("verify --json carries SPEC's fields; usage errors exit 2 with the known rule sets") {
  auto r = runCairn("verify '" + sourcePath("shapes/squares-centre/square-03.shape") +
                    "' --rules physical --json");
  CHECK(r.exitCode == 1);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* f : {"rules", "states", "transitions", "verdict", "violations", "counterexample",
                        "elapsed_seconds", "protocol_states", "layers"})
    CHECK(j.contains(f));
  CHECK(j["rules"] == "physical");
  CHECK(j["verdict"] == "counterexample");
  CHECK(j["counterexample"]["kind"] == "blocked");
  CHECK(j["counterexample"]["trace"].size() == 4);
  for (const char* k : {"dead_end", "blocked", "trapped"}) CHECK(j["violations"].contains(k));
  CHECK(j["violations"]["blocked"].get<int>() > 0);

  r = runCairn("verify '" + sourcePath("shapes/squares-centre/square-03.shape") +
               "' --rules row --json");
  CHECK(r.exitCode == 0);
  const auto k = nlohmann::json::parse(r.out);
  CHECK(k["verdict"] == "correct");
  CHECK(k["states"] == 131);  // 1 + 4 + 14 + 28 + 37 + 28 + 14 + 4 + 1, one layer per block
  CHECK(k["transitions"] == 400);
  CHECK(k["counterexample"].is_null());

  r = runCairn("verify '" + sourcePath("shapes/squares-centre/square-03.shape") + "' --rules rows");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("unknown rule set 'rows'; the rule sets are: adjacent, physical, row") !=
        std::string::npos);
  r = runCairn("verify '" + sourcePath("shapes/squares-centre/square-03.shape") +
               "' --rules row --variant 1A");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--variant: applies to --rules alg1 only") != std::string::npos);
}

TEST_CASE("verify --all-markers reports every marker and which fail") {
  auto r = runCairn("verify '" + sourcePath("shapes/paper/square-03.shape") +
                    "' --rules physical --all-markers --json");
  CHECK(r.exitCode == 1);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["markers"].size() == 9);
  int failing = 0;
  for (const auto& m : j["markers"]) failing += m["verdict"] == "counterexample";
  // Every marker of a 3 x 3 square leads to a blocked site under physical: the four blocks
  // around a side's middle site can always be placed first.
  CHECK(failing == 9);
  CHECK(j["verdict"] == "counterexample");
  // The first failing marker in row-major order: the south-west corner.
  CHECK(j["counterexample"]["marker"] == nlohmann::json::array({0, -2}));

  r = runCairn("verify '" + sourcePath("shapes/paper/square-03.shape") +
               "' --rules row --all-markers");
  CHECK(r.exitCode == 0);
  CHECK(r.out.find("correct for all 9") != std::string::npos);
}

TEST_CASE("verify warns about an invalid design on stderr but still verifies it") {
  auto r = runCairn("verify '" + sourcePath("shapes/adversarial/hole-one-cell.shape") +
                    "' --rules row --json");
  CHECK((r.exitCode == 0 || r.exitCode == 1));
  CHECK(r.err.find("is not a valid design (hole") != std::string::npos);
  CHECK_NOTHROW(nlohmann::json::parse(r.out));
}

TEST_CASE("cairn rules lists every rule set with its source") {
  auto r = runCairn("rules --json");
  CHECK(r.exitCode == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["rules"].size() == ruleSets().size());
  CHECK(j["rules"][2]["name"] == "row");
  CHECK(j["rules"][2]["source"] == ruleSets()[2].source);
  r = runCairn("rules");
  // Names are padded to the longest ("alg2-fixed") so descriptions line up.
  CHECK(r.out.find("physical    adjacent and not between two blocks on opposite sides") !=
        std::string::npos);
}

TEST_CASE("the estimate of a search's total states brackets the truth on a real profile") {
  // The whole 6 x 6 square under row (709,207 states in 36 layers), cut after each layer as a
  // running search sees it.
  const ShapeMap d =
      cairn::geometry::readShapeFile(sourcePath("shapes/squares-centre/square-06.shape"));
  const Verification v = verify(d, "row", false);
  REQUIRE(v.verdict == Verdict::Correct);
  const std::vector<std::uint64_t>& layers = v.stats.layerStates;
  const std::size_t last = layers.size() - 1;
  const double truth = static_cast<double>(v.stats.states);
  std::size_t peak = 0;
  for (std::size_t k = 0; k < layers.size(); ++k)
    if (layers[k] > layers[peak]) peak = k;
  for (std::size_t k = 0; k < last; ++k) {
    CAPTURE(k);
    const auto e = cairn::verifier::estimateTotalStates(
        std::span<const std::uint64_t>(layers.data(), k), last);
    if (k < 7) {
      CHECK_FALSE(e.has_value());
    } else if (e) {
      CHECK(e->low <= 1.05 * truth);  // low is what the warning relies on: never far above
      CHECK(e->central >= 0.3 * truth);
      CHECK(e->central <= 3.0 * truth);
      if (k > peak) CHECK(std::abs(e->central / truth - 1) < 0.25);
    } else {
      CHECK(k < peak);  // only while the layers still grow faster and faster
    }
  }
}

namespace {

// Random keys as a layer's bucket has them: the leading bits shared, `spread` bits below them
// random, some keys repeated.
template <std::size_t K>
std::vector<std::array<cairn::verifier::Word, K>> bucketKeys(std::mt19937_64& random, std::size_t n,
                                                             int spread) {
  using Key = std::array<cairn::verifier::Word, K>;
  Key prefix{};
  for (auto& w : prefix) w = random();
  std::vector<Key> keys;
  for (std::size_t i = 0; i < n; ++i) {
    if (!keys.empty() && random() % 8 == 0) {
      keys.push_back(keys[random() % keys.size()]);
      continue;
    }
    Key k = prefix;
    // Replace the lowest `spread` bits of the key (word K - 1 least significant) by random ones.
    int left = spread;
    for (std::size_t j = K; j-- > 0 && left > 0;) {
      const int bits = std::min(left, 64);
      const cairn::verifier::Word mask =
          bits == 64 ? ~cairn::verifier::Word{0} : (cairn::verifier::Word{1} << bits) - 1;
      k[j] = (k[j] & ~mask) | (random() & mask);
      left -= bits;
    }
    keys.push_back(k);
  }
  return keys;
}

template <std::size_t K>
void checkSortKeys() {
  std::mt19937_64 random(29);
  std::vector<std::array<cairn::verifier::Word, K>> buffer;
  for (std::size_t n : {0, 1, 255, 256, 300, 5000})
    for (int spread : {1, 3, 11, 12, 40, 64, 70, static_cast<int>(64 * K)}) {
      auto keys = bucketKeys<K>(random, n, spread);
      auto expected = keys;
      std::sort(expected.begin(), expected.end());
      cairn::verifier::key_coding::sortKeys<K>(keys, buffer);
      INFO("n " << n << ", spread " << spread);
      CHECK(keys == expected);
    }
}

}  // namespace

TEST_CASE("sortKeys orders keys of every width as std::sort does") {
  checkSortKeys<1>();
  checkSortKeys<2>();
  checkSortKeys<4>();
}

TEST_CASE("sortKeys orders three-word keys and large buckets, range within range") {
  // Buckets big enough that the wide-key sort counts on a digit inside each range of the first
  // digit, and again inside those; narrow spreads make most keys share their top bits.
  std::mt19937_64 random(24);
  for (std::size_t n : {64, 65, 1000, 200000})
    for (int spread : {6, 20, 64, 130, 192}) {
      auto keys = bucketKeys<3>(random, n, spread);
      auto expected = keys;
      std::sort(expected.begin(), expected.end());
      std::vector<std::array<cairn::verifier::Word, 3>> buffer;
      cairn::verifier::key_coding::sortKeys<3>(keys, buffer);
      INFO("n " << n << ", spread " << spread);
      CHECK(keys == expected);
    }
  checkSortKeys<3>();
}

namespace {

// Keys like a bucket of growing partial structures: every key sets the first `run` bits of its
// bit string (word 0's most significant bit first), `run` taken from a few values, and then a
// few bits from a small set of positions spread over all words, some of them 58 to 70 bits
// apart (keys that agree on the 64 bits below their first difference and differ later), with
// repeats. Their bits take few values in any short stretch, so the wide-key sort goes through
// many counting passes, ranks, ties in the ranks, and its depth limit.
template <std::size_t K>
std::vector<std::array<cairn::verifier::Word, K>> correlatedKeys(std::mt19937_64& random,
                                                                 std::size_t n) {
  using Key = std::array<cairn::verifier::Word, K>;
  constexpr int kBits = static_cast<int>(64 * K);
  const auto setBit = [](Key& k, int b) {
    k[static_cast<std::size_t>(b / 64)] |= cairn::verifier::Word{1} << (63 - b % 64);
  };
  std::vector<int> runs, spots;
  for (int i = 0; i < 4; ++i) runs.push_back(static_cast<int>(random() % kBits));
  for (int i = 0; i < 6; ++i) {
    const int b = static_cast<int>(random() % kBits);
    spots.push_back(b);
    const int far = b + 58 + static_cast<int>(random() % 13);
    if (far < kBits) spots.push_back(far);
  }
  std::vector<Key> keys;
  for (std::size_t i = 0; i < n; ++i) {
    if (!keys.empty() && random() % 8 == 0) {
      keys.push_back(keys[random() % keys.size()]);
      continue;
    }
    Key k{};
    const int run = runs[random() % runs.size()];
    for (int b = 0; b < run; ++b) setBit(k, b);
    for (int b : spots)
      if (random() % 2 == 0) setBit(k, b);
    keys.push_back(k);
  }
  return keys;
}

template <std::size_t K>
void checkCorrelatedSort() {
  std::mt19937_64 random(K * 31 + 7);
  std::vector<std::array<cairn::verifier::Word, K>> buffer;
  // Sizes on both sides of the ranked sort (32 keys), the one-word sort's std::sort (64) and the
  // digit widths (powers of two).
  for (std::size_t n : {0, 1, 2, 3, 5, 17, 31, 32, 33, 63, 64, 65, 127, 129, 700, 4096, 20000})
    for (int round = 0; round < 6; ++round) {
      auto keys = correlatedKeys<K>(random, n);
      auto expected = keys;
      std::sort(expected.begin(), expected.end());
      cairn::verifier::key_coding::sortKeys<K>(keys, buffer);
      INFO("K " << K << ", n " << n << ", round " << round);
      CHECK(keys == expected);
    }
}

}  // namespace

TEST_CASE("sortKeys orders correlated keys with long shared runs as std::sort does") {
  checkCorrelatedSort<1>();
  checkCorrelatedSort<2>();
  checkCorrelatedSort<3>();
  checkCorrelatedSort<4>();
}

TEST_CASE("the one-word sort skips bits no key changes and orders as std::sort does") {
  using Key = std::array<cairn::verifier::Word, 1>;
  using cairn::verifier::Word;
  std::mt19937_64 random(37);
  // Keys that differ in a few groups of 1 to 12 bits anywhere from the lowest bit to the highest
  // (overlapping or apart), with constant runs of any length between them, some a single bit:
  // the digits placed over the groups alone must still cover every bit that differs.
  for (std::size_t n : {64, 65, 300, 511, 512, 5000, 40000})
    for (int round = 0; round < 12; ++round) {
      Word groups = 0;
      for (int g = 0, count = 1 + static_cast<int>(random() % 5); g < count; ++g) {
        const int width = 1 + static_cast<int>(random() % 12);
        const int lo = static_cast<int>(random() % (65 - width));
        groups |= (width == 64 ? ~Word{0} : (Word{1} << width) - 1) << lo;
      }
      const Word fixed = random() & ~groups;
      std::vector<Key> keys(n);
      for (Key& k : keys) k[0] = fixed | (random() & groups);
      if (round % 3 == 0)  // repeats
        for (std::size_t i = 1; i < n; i += 3) keys[i] = keys[random() % i];
      auto expected = keys;
      std::sort(expected.begin(), expected.end());
      std::vector<Key> buffer(n);
      const Key* sorted = cairn::verifier::key_coding::sortKeysIn<1>(keys.data(), buffer.data(), n);
      INFO("n " << n << ", groups " << std::hex << groups);
      REQUIRE((sorted == keys.data() || sorted == buffer.data()));
      CHECK(std::equal(expected.begin(), expected.end(), sorted));
    }
}

TEST_CASE("sortKeysIn with the spread gathered by its caller sorts as the one that gathers it") {
  using cairn::verifier::Word;
  namespace kc = cairn::verifier::key_coding;
  using Key = std::array<Word, 1>;
  std::mt19937_64 random(41);
  // As the deduplication gathers it: one key at a time, in any order, repeats included.
  for (std::size_t n : {0, 1, 2, 63, 64, 65, 1000, 5000, 30000})
    for (int round = 0; round < 8; ++round) {
      Word groups = 0;
      for (int g = 0, count = 1 + static_cast<int>(random() % 4); g < count; ++g) {
        const int width = 1 + static_cast<int>(random() % 14);
        groups |= ((Word{1} << width) - 1) << (random() % (65 - width));
      }
      const Word fixed = random() & ~groups;
      std::vector<Key> keys(n);
      for (Key& k : keys) k[0] = fixed | (random() & groups);
      kc::KeySpread<1> spread;
      for (std::size_t i = 0; i < 2 * n; ++i) spread(keys[random() % n]);
      for (const Key& k : keys) spread(k);
      auto gathered = keys, expected = keys;
      std::vector<Key> buffer(n), buffer2(n);
      const Key* own = kc::sortKeysIn<1>(keys.data(), buffer.data(), n);
      const Key* given = kc::sortKeysIn<1>(gathered.data(), buffer2.data(), n, spread);
      std::sort(expected.begin(), expected.end());
      INFO("n " << n << ", groups " << std::hex << groups);
      CHECK(std::equal(expected.begin(), expected.end(), own));
      CHECK(std::equal(expected.begin(), expected.end(), given));
    }
  // Wider keys have no spread: the sort finds its own differences.
  using Key3 = std::array<Word, 3>;
  std::vector<Key3> wide(3000);
  for (Key3& k : wide) k = {random() % 5, random() % 7, random()};
  auto expected = wide;
  std::sort(expected.begin(), expected.end());
  std::vector<Key3> buffer(wide.size());
  const Key3* sorted =
      kc::sortKeysIn<3>(wide.data(), buffer.data(), wide.size(), kc::KeySpread<3>{});
  CHECK(std::equal(expected.begin(), expected.end(), sorted));
}

TEST_CASE("sortKeysIn leaves the keys sorted in the array it returns, after an odd or even pass count") {
  using Key = std::array<cairn::verifier::Word, 1>;
  std::mt19937_64 random(31);
  // Spreads of 12 to 60 bits give one to five digit passes on 5000 keys (digits of 12 bits).
  for (int spread : {8, 12, 20, 24, 30, 36, 48, 60, 64})
    for (std::size_t n : {64, 300, 5000}) {
      auto keys = bucketKeys<1>(random, n, spread);
      auto expected = keys;
      std::sort(expected.begin(), expected.end());
      std::vector<Key> buffer(n);
      const Key* sorted = cairn::verifier::key_coding::sortKeysIn<1>(keys.data(), buffer.data(), n);
      INFO("n " << n << ", spread " << spread);
      REQUIRE((sorted == keys.data() || sorted == buffer.data()));
      CHECK(std::equal(expected.begin(), expected.end(), sorted));
    }
}
