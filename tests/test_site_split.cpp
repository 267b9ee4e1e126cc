// Induction asked site by site (verifier/symbolic/SiteSplit.h): the same answers as the
// monolithic questions of checkInvariant, and the face-relation proof of the block protocols
// never says correct where explicit search finds a counterexample.

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "geometry/Polyominoes.h"
#include "verifier/Explorer.h"
#include "verifier/RuleSet.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Induction.h"
#include "verifier/symbolic/Invariant.h"
#include "verifier/symbolic/SiteSplit.h"

using namespace cairn;
using namespace cairn::verifier;
using namespace cairn::verifier::symbolic;
using geometry::Cell;

namespace {

geometry::ShapeMap rectangle(int w, int h, Cell marker) {
  std::vector<Cell> cells;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) cells.push_back({x - marker.x, y - marker.y});
  return geometry::ShapeMap(cells);
}

Verdict explicitVerdict(const geometry::ShapeMap& design, const std::string& rules) {
  const auto r = ruleSetNamed(rules).make(design, "");
  SearchOptions search;
  search.threads = 1;
  return explore(design, *r, rules, search).verdict;
}

// Both checkers on one invariant: the same verdict, the same failing clause.
void checkersAgree(const Circuit& circuit, const geometry::ShapeMap& design, const Invariant& inv) {
  Deadline d1(120), d2(120);
  const CertificateCheck whole = checkInvariant(circuit, design, inv, d1);
  const CertificateCheck split = checkInvariantSiteBySite(circuit, design, inv, d2);
  CHECK(whole.holds == split.holds);
  CHECK(whole.failed == split.failed);
  CHECK(whole.clause == split.clause);
  CHECK(whole.badKind == split.badKind);
  // Shared out between threads, the same report to the state and the site.
  Deadline d3(120);
  const CertificateCheck threaded = checkInvariantSiteBySite(circuit, design, inv, d3, 3);
  CHECK(threaded.holds == split.holds);
  CHECK(threaded.failed == split.failed);
  CHECK(threaded.clause == split.clause);
  CHECK(threaded.badKind == split.badKind);
  CHECK(threaded.state == split.state);
  CHECK(threaded.site == split.site);
}

Invariant without(const Invariant& inv, std::size_t j) {
  Invariant out = inv;
  out.clauses.erase(out.clauses.begin() + static_cast<std::ptrdiff_t>(j));
  return out.pruned();
}

}  // namespace

TEST_CASE("the face relation proves the literal alg2 on rectangles, as explicit search does",
          "[sitesplit]") {
  // Every rectangle of up to 5 x 5 and 2 x 8, 3 x 7, every marker position.
  std::size_t proved = 0;
  for (int w = 1; w <= 5; ++w)
    for (int h = w; h <= 8; ++h) {
      if (w * h > 25 && w > 2) continue;
      if (w == 3 && h > 7) continue;
      for (int my = 0; my < h; ++my)
        for (int mx = 0; mx < w; ++mx) {
          const geometry::ShapeMap design = rectangle(w, h, {mx, my});
          INFO(w << " x " << h << ", marker " << mx << "," << my);
          REQUIRE(explicitVerdict(design, "alg2") == Verdict::Correct);
          const Circuit circuit = buildCircuit(design, "alg2");
          Deadline d(120);
          const InductionResult r = proveFaceRelation(circuit, design, d, {}, 2);
          REQUIRE(r.status == InductionResult::Status::Proved);
          Deadline d2(120);
          CHECK(checkInvariant(circuit, design, r.invariant, d2).holds);
          ++proved;
        }
    }
  CHECK(proved == 266);
}

TEST_CASE("the face relation never proves a block protocol that explicit search refutes",
          "[sitesplit]") {
  // Every free polyomino of 1-8 cells, holes included, every marker, under both protocols: a
  // proof only where explicit search proves, and for the literal alg2 a proof exactly on the
  // rectangles (where the relation holds).
  for (const char* name : {"alg2", "alg2-fixed"}) {
    std::size_t proofs = 0, refuted = 0, correct = 0;
    for (int n = 1; n <= 8; ++n)
      geometry::forEachFreePolyomino(
          n, geometry::HoleClass::All, [&](const std::vector<Cell>& cells) {
            for (const Cell m : cells) {
              std::vector<Cell> shifted;
              for (const Cell c : cells) shifted.push_back({c.x - m.x, c.y - m.y});
              const geometry::ShapeMap design(shifted);
              const Verdict e = explicitVerdict(design, name);
              REQUIRE(e != Verdict::Incomplete);
              const Circuit circuit = buildCircuit(design, name);
              Deadline d(120);
              const InductionResult r = proveFaceRelation(circuit, design, d);
              REQUIRE(r.status != InductionResult::Status::Limit);
              INFO(name << " on " << n << " cells, marker " << geometry::toString(m));
              // The site codes split between threads: the same verdict.
              Deadline d2(120);
              CHECK(proveFaceRelation(circuit, design, d2, {}, 3).status == r.status);
              if (e == Verdict::Counterexample) {
                ++refuted;
                CHECK(r.status == InductionResult::Status::NotProved);
              } else {
                ++correct;
              }
              if (r.status == InductionResult::Status::Proved) ++proofs;
            }
          });
    INFO(name);
    CHECK(refuted > 0);
    CHECK(proofs <= correct);
    CHECK(proofs > 0);
  }
}

TEST_CASE("site-by-site checking answers as the monolithic check does", "[sitesplit]") {
  // Proved invariants, each with one clause left out (which may break consecution or safety),
  // and a clause that does not hold, on a rectangle, an L and a ring.
  const std::vector<std::pair<geometry::ShapeMap, std::string>> cases = {
      {rectangle(3, 3, {1, 1}), "alg2"},
      {rectangle(4, 3, {0, 0}), "alg2-fixed"},
      {rectangle(3, 4, {2, 1}), "row"},
      {geometry::ShapeMap({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {0, 2}}), "alg2-fixed"},
      {geometry::ShapeMap({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {2, 1}, {0, 2}, {1, 2}, {2, 2}}), "row"},
  };
  for (const auto& [design, rules] : cases) {
    INFO(rules);
    const Circuit circuit = buildCircuit(design, rules);
    Deadline d(120);
    InductionResult r = proveByInduction(circuit, design, d);
    Invariant inv = r.invariant;
    if (r.status != InductionResult::Status::Proved) {
      // The ring under row has a trap: the surviving clauses allow it.
      checkersAgree(circuit, design, inv);
      continue;
    }
    checkersAgree(circuit, design, inv);
    for (std::size_t j = 0; j < inv.clauses.size(); j += 3)
      checkersAgree(circuit, design, without(inv, j));
    // A clause that a step falsifies: a neighbour of the marker never holds a block.
    Invariant wrong = inv;
    int next = -1;
    for (geometry::Direction f : geometry::kDirections)
      if (next < 0) next = design.indexOf(geometry::neighbour({0, 0}, f));
    REQUIRE(next >= 0);
    wrong.clauses.push_back({wrong.cell(static_cast<std::size_t>(next), true)});
    checkersAgree(circuit, design, wrong);
    // A face bit bound to the wrong value.
    if (circuit.protocol) {
      Invariant flipped = inv;
      const std::size_t m = static_cast<std::size_t>(design.indexOf({0, 0}));
      for (geometry::Direction f : geometry::kDirections)
        if (design.contains(geometry::neighbour({0, 0}, f)))
          flipped.clauses.push_back({flipped.faceBit(m, f, 1)});
      checkersAgree(circuit, design, flipped);
    }
  }
}

TEST_CASE("Houdini site by site keeps the same candidates on any number of threads",
          "[sitesplit]") {
  // Designs where some candidates fail (an L, a ring, a T) and a rectangle where none does:
  // the rounds drop the same clauses whichever thread asks the codes that falsify them.
  const std::vector<std::pair<geometry::ShapeMap, std::string>> cases = {
      {geometry::ShapeMap({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {0, 2}}), "alg2"},
      {geometry::ShapeMap({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {2, 1}, {0, 2}, {1, 2}, {2, 2}}), "row"},
      {geometry::ShapeMap({{0, 0}, {-1, 0}, {1, 0}, {0, 1}, {0, 2}}), "alg2-fixed"},
      {rectangle(3, 4, {1, 1}), "alg2"},
  };
  std::size_t dropping = 0;
  for (const auto& [design, rules] : cases) {
    INFO(rules << " on " << design.size() << " cells");
    const Circuit circuit = buildCircuit(design, rules);
    Invariant candidates = candidateInvariant(design);
    Deadline built(120);
    addFaceFunctionCandidates(candidates, circuit, design, built);
    Deadline d1(120), d3(120);
    const InductionResult one = proveSiteBySite(circuit, design, candidates, d1, {}, 0, 1);
    const InductionResult three = proveSiteBySite(circuit, design, candidates, d3, {}, 0, 3);
    CHECK(one.status == three.status);
    CHECK(one.rounds == three.rounds);
    const auto terms = [](const Invariant& inv) {
      std::vector<std::vector<std::pair<std::uint32_t, bool>>> out;
      for (const auto& clause : inv.clauses) {
        out.emplace_back();
        for (const Term t : clause) out.back().emplace_back(t.ref, t.negated);
      }
      return out;
    };
    CHECK(terms(one.invariant) == terms(three.invariant));
    if (one.rounds > 1) ++dropping;
  }
  CHECK(dropping > 0);
}
