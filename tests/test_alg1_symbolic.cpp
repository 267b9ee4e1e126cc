// The alg1 circuit (verifier/rules/Alg1Circuit.cpp) against explicit search.
//
// The circuit over-approximates Alg 1's attachment sites, so induction on it proves alg1 or
// gives up; it must never prove alg1 where explicit search finds a counterexample. Where explicit
// search proves alg1 and induction does not, the abstraction (or the templates) was too coarse:
// the tests count those cases and print the coverage, they do not fail on them. A counterexample
// of the circuit is reported only when it replays under the alg1 rule set.

#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "geometry/Polyominoes.h"
#include "tests/CliRunner.h"
#include "tests/ShapeLibrary.h"
#include "verifier/Explorer.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"
#include "verifier/rules/Alg1.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Engine.h"
#include "verifier/symbolic/Induction.h"
#include "verifier/symbolic/Invariant.h"

using namespace cairn;
using namespace cairn::verifier;
using namespace cairn::verifier::symbolic;

namespace {

struct Tally {
  std::size_t cases = 0, explicitCorrect = 0, explicitCounterexamples = 0, proved = 0;
  std::size_t refused = 0;  // the encoder refused the design (1A, start in a hole)
  std::size_t certificates = 0;
};

// The design of `cells` with the marker at cells[m], marker-relative.
geometry::ShapeMap withMarker(const std::vector<geometry::Cell>& cells, std::size_t m,
                              std::optional<geometry::Direction> edge = std::nullopt) {
  std::vector<geometry::Cell> rel;
  for (const geometry::Cell c : cells) rel.push_back({c.x - cells[m].x, c.y - cells[m].y});
  geometry::ShapeMap::Header h;
  h.markerEdge = edge;
  return geometry::ShapeMap(std::move(rel), h);
}

// Explicit search and induction on one (design, variant); records both in `t`. Returns whether
// induction proved it. Checks that a proof's certificate round-trips and is rejected without
// a clause it does not imply.
bool compare(const geometry::ShapeMap& design, const std::string& variant, Tally& t,
             std::uint64_t maxStates = 0) {
  const std::unique_ptr<RuleSet> rules = alg1RuleSet().make(design, variant);
  SearchOptions search;
  search.threads = 1;
  search.maxStates = maxStates;
  const Verification ex = explore(design, *rules, "alg1", search);
  if (ex.verdict == Verdict::Incomplete) return false;
  ++t.cases;
  (ex.verdict == Verdict::Correct ? t.explicitCorrect : t.explicitCounterexamples)++;
  const std::string key = circuitKey("alg1", variant);
  Circuit circuit;
  try {
    circuit = buildCircuit(design, key);
  } catch (const std::invalid_argument& e) {
    // Only 1A refuses, and only where its start site lies in a hole of the design.
    CHECK(variant == "1A");
    CHECK(std::string(e.what()).find("lies in a hole of the design") != std::string::npos);
    ++t.refused;
    return false;
  }
  CHECK(circuit.overApproximate);
  Deadline d(60);
  const InductionResult r = proveByInduction(circuit, design, d);
  REQUIRE(r.status != InductionResult::Status::Limit);
  if (r.status != InductionResult::Status::Proved) return false;
  // The soundness check: never a proof where explicit search has a counterexample.
  CHECK(ex.verdict == Verdict::Correct);
  if (ex.verdict != Verdict::Correct) return false;
  ++t.proved;
  const ParsedCertificate parsed =
      parseCertificate(writeCertificate(design, key, r.invariant), design);
  CHECK(parsed.rules == key);
  CHECK(checkInvariant(circuit, design, parsed.invariant, d).holds);
  // Tampered: "cell j never holds a block" for a non-marker cell j. Alg 1 completes the design,
  // so some reachable state satisfies the invariant and attaches at j: the step check fails.
  Invariant tampered = parsed.invariant;
  const std::size_t j = design.cells()[0] == geometry::Cell{0, 0} ? 1 : 0;
  tampered.clauses.push_back({tampered.cell(j, true)});
  const CertificateCheck c = checkInvariant(circuit, design, tampered, d);
  CHECK_FALSE(c.holds);
  CHECK(c.failed == "step");
  CHECK(c.clause == tampered.clauses.size() - 1);
  ++t.certificates;
  return true;
}

void printTally(const std::string& what, const Tally& t) {
  std::printf(
      "%s: %zu cases, explicit correct %zu / counterexample %zu; induction proved %zu of the "
      "%zu correct (%.1f %%), %zu refused (1A start in a hole)\n",
      what.c_str(), t.cases, t.explicitCorrect, t.explicitCounterexamples, t.proved,
      t.explicitCorrect, t.explicitCorrect ? 100.0 * t.proved / t.explicitCorrect : 0.0, t.refused);
}

}  // namespace

TEST_CASE("alg1 circuit: every design of up to 8 cells, holes included, every marker, 1B") {
  Tally t;
  for (int n = 2; n <= 8; ++n)
    geometry::forEachFreePolyomino(n, geometry::HoleClass::All,
                                   [&](const std::vector<geometry::Cell>& cells) {
                                     for (std::size_t m = 0; m < cells.size(); ++m) {
                                       const geometry::ShapeMap design = withMarker(cells, m);
                                       INFO("design of " << n << " cells, marker " << m);
                                       compare(design, "1B", t);
                                     }
                                   });
  printTally("alg1 1B, designs of 2-8 cells", t);
  CHECK(t.explicitCounterexamples > 0);  // designs with holes, where 1B fails
  CHECK(t.proved > 0);
}

TEST_CASE("alg1 circuit: every design of up to 7 cells, every marker and outward edge, 1A") {
  Tally t;
  for (int n = 2; n <= 7; ++n)
    geometry::forEachFreePolyomino(n, geometry::HoleClass::All,
                                   [&](const std::vector<geometry::Cell>& cells) {
                                     for (std::size_t m = 0; m < cells.size(); ++m)
                                       for (geometry::Direction e : geometry::kDirections) {
                                         const geometry::ShapeMap design = withMarker(cells, m, e);
                                         if (design.contains(geometry::neighbour({0, 0}, e)))
                                           continue;
                                         INFO("design of " << n << " cells, marker " << m
                                                           << ", edge " << geometry::toString(e));
                                         compare(design, "1A", t);
                                       }
                                   });
  printTally("alg1 1A, designs of 2-7 cells", t);
  CHECK(t.proved > 0);
}

TEST_CASE("alg1 circuit: library designs of up to 40 cells, 1A, 1B and 1C") {
  for (const std::string variant : {"1B", "1C", "1A"}) {
    Tally t;
    for (const std::string& file : test::shapeFiles("shapes")) {
      geometry::ShapeMap design;
      try {
        design = geometry::readShapeFile(file);
      } catch (const std::exception&) {
        continue;
      }
      if (design.size() > 40 || design.size() < 2) continue;
      INFO(file << " under alg1 " << variant);
      try {
        (void)alg1RuleSet().make(design, variant);
      } catch (const std::invalid_argument&) {
        continue;  // 1A without an outward marker-edge
      }
      compare(design, variant, t, 3'000'000);
    }
    printTally("alg1 " + variant + ", library designs of at most 40 cells", t);
    CHECK(t.proved > 0);
  }
}

TEST_CASE("alg1 circuit: a counterexample of the abstraction is reported only when it replays") {
  // The abstraction is tight on small designs: among those of 7 and 8 cells with holes, BMC on
  // the circuit finds no counterexample that alg1 does not follow. So the spurious case is built
  // by hand: a trace that alg1 refuses, as an engine would hand it over.
  const geometry::ShapeMap bar = geometry::parseShape("M###\n", "test");
  SymbolicOutcome abstract;
  abstract.engine = "pdr";
  abstract.verdict = Verdict::Counterexample;
  abstract.trace = {{2, 0}};  // not adjacent to the marker: no robot attaches there
  abstract.violated = {Property::DeadEnd};
  const SymbolicOutcome o = confirmUnderRules(abstract, bar, "alg1:1B");
  CHECK(o.verdict == Verdict::Incomplete);
  CHECK(o.limit == Limit::Engine);
  CHECK(o.engine == "pdr");
  CHECK(o.trace.empty());
  CHECK(o.reason ==
        "the abstraction allows a 1-step trace to a state with dead_end that alg1 does not follow: "
        "its step 1, (2, 0), is not a site alg1 attaches at (no robot running Alg 1 attaches at "
        "(2, 0): robots starting anywhere on the perimeter attach only at (1, 0))");
  // A trace alg1 follows but whose state violates nothing under alg1.
  abstract.trace = {{1, 0}};
  const SymbolicOutcome clean = confirmUnderRules(abstract, bar, "alg1:1B");
  CHECK(clean.verdict == Verdict::Incomplete);
  CHECK(clean.reason.find("under alg1 the state it reaches violates nothing") != std::string::npos);
  // Past the explicit rule sets' size the trace cannot be replayed, so it is not reported.
  const geometry::ShapeMap longBar =
      geometry::parseShape("M" + std::string(600, '#') + "\n", "test");
  const SymbolicOutcome large = confirmUnderRules(abstract, longBar, "alg1:1B");
  CHECK(large.verdict == Verdict::Incomplete);
  CHECK(large.reason.find("more than 512 cells, too many to replay") != std::string::npos);

  // Real counterexamples (designs with holes): the engines report them, and they replay; the
  // violations are alg1's own.
  std::size_t real = 0;
  geometry::forEachFreePolyomino(
      8, geometry::HoleClass::WithHoles, [&](const std::vector<geometry::Cell>& cells) {
        for (std::size_t m = 0; m < cells.size() && real < 3; ++m) {
          const geometry::ShapeMap design = withMarker(cells, m);
          const std::unique_ptr<RuleSet> rules = alg1RuleSet().make(design, "1B");
          SearchOptions search;
          search.threads = 1;
          const Verification ex = explore(design, *rules, "alg1", search);
          if (ex.verdict != Verdict::Counterexample) continue;
          INFO("design of 8 cells, marker " << m);
          SymbolicOptions options;
          options.timeLimitSeconds = 60;
          const SymbolicOutcome s = verifySymbolically(design, "alg1:1B", "pdr", options);
          REQUIRE(s.verdict == Verdict::Counterexample);
          const ReplayResult r = replay(design, *rules, s.trace);
          CHECK_FALSE(r.refused);
          REQUIRE_FALSE(r.violations.empty());
          CHECK(s.violated.front() == r.violations.front().kind);
          CHECK(s.trace.size() == ex.counterexample->trace.size());
          ++real;
        }
      });
  CHECK(real == 3);
}

TEST_CASE("alg1 through the CLI: verify --engine induction, certificates, export-aiger") {
  const std::string shape = "'" + test::sourcePath("shapes/squares-centre/square-07.shape") + "'";
  const std::string cert = "/tmp/cairn_alg1_cert_" + std::to_string(::getpid());
  const std::string bad = cert + ".bad";
  const auto vr =
      test::runCairn("verify " + shape +
                     " --rules alg1 --variant 1C --engine induction --json --certificate " + cert);
  REQUIRE(vr.exitCode == 0);
  const auto doc = nlohmann::json::parse(vr.out);
  CHECK(doc["verdict"] == "correct");
  CHECK(doc["engine"] == "induction");
  const std::string text = test::slurp(cert);
  CHECK(text.find("\nrules alg1:1C\n") != std::string::npos);
  CHECK(test::runCairn("check-certificate " + shape + " --rules alg1 --variant 1C " + cert)
            .exitCode == 0);
  // The certificate names its variant: without --variant it is the one checked, and another
  // variant is an input error.
  CHECK(test::runCairn("check-certificate " + shape + " --rules alg1 " + cert).exitCode == 0);
  const auto other =
      test::runCairn("check-certificate " + shape + " --rules alg1 --variant 1B " + cert);
  CHECK(other.exitCode == 2);
  CHECK(other.err.find("1B contradicts the certificate") != std::string::npos);
  // Tampered: a clause that no block ever joins the marker's east side is refused.
  const std::string endLine = text.substr(text.rfind("end "));
  std::istringstream words(endLine);
  std::string endWord;
  std::size_t defs = 0, clauses = 0;
  words >> endWord >> defs >> clauses;
  std::ofstream(bad) << text.substr(0, text.rfind("end ")) << "clause !1,0\nend " << defs << " "
                     << clauses + 1 << "\n";
  const auto br =
      test::runCairn("check-certificate " + shape + " --rules alg1 --variant 1C " + bad);
  CHECK(br.exitCode == 1);
  CHECK(br.out.find("is not preserved: attaching at (1, 0)") != std::string::npos);
  // The text report's hint, run as printed, checks the certificate: it names the variant and the
  // marker verify was given.
  const auto tr = test::runCairn("verify " + shape +
                                 " --rules alg1 --variant 1C --marker 1,1 --engine induction "
                                 "--certificate " + cert);
  REQUIRE(tr.exitCode == 0);
  CHECK(tr.out.find("alg1 (1C) on ") != std::string::npos);
  const std::size_t hint = tr.out.find("check-certificate ");
  REQUIRE(hint != std::string::npos);
  const std::string typed = tr.out.substr(hint, tr.out.find(')', hint) - hint);
  CHECK(typed.find(" --variant 1C") != std::string::npos);
  CHECK(typed.find(" --marker 1,1") != std::string::npos);
  CHECK(test::runCairn(typed).exitCode == 0);
  // export-aiger writes alg1's circuit.
  const auto ar = test::runCairn("export-aiger " + shape + " --rules alg1 --variant 1B");
  CHECK(ar.exitCode == 0);
  CHECK(ar.out.rfind("aag ", 0) == 0);
  CHECK(ar.out.find("rules alg1:1B") != std::string::npos);
  std::remove(cert.c_str());
  std::remove(bad.c_str());
}
