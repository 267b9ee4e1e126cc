// A rule set added from outside the verifier (tests/rules/EastNorth.h) with one registry line:
// the symbolic engines prove it by induction, the AIGER export writes its circuit, the Promela
// export its model, and every engine agrees with explicit search on it. Nothing in the engines
// names it.

#include <stdlib.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/InputError.h"
#include "geometry/Polyominoes.h"
#include "geometry/ShapeParser.h"
#include "tests/CliRunner.h"
#include "tests/rules/EastNorth.h"
#include "verifier/DesignSymmetry.h"
#include "verifier/Explorer.h"
#include "verifier/PromelaExport.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Cnf.h"
#include "verifier/symbolic/Engine.h"
#include "verifier/symbolic/Induction.h"
#include "verifier/symbolic/Invariant.h"

using namespace cairn;
using namespace cairn::verifier;
using namespace cairn::verifier::symbolic;

namespace {

// The registry line.
const RuleSetInfo& kEastNorth = addTestRuleSet(test::eastNorthRuleSet());

const std::string kName = "east-north";

Verification explicitly(const geometry::ShapeMap& design, bool all = false) {
  SearchOptions search;
  search.threads = 1;
  search.exploreAll = all;
  return explore(design, *kEastNorth.make(design, ""), kName, search);
}

// The designs of up to `maxCells` cells, holes included, each with its marker at every cell.
std::vector<geometry::ShapeMap> smallDesigns(int maxCells) {
  std::vector<geometry::ShapeMap> out;
  for (int n = 2; n <= maxCells; ++n)
    for (auto holes : {geometry::HoleClass::HoleFree, geometry::HoleClass::WithHoles})
      geometry::forEachFreePolyomino(n, holes, [&](const std::vector<geometry::Cell>& cells) {
        for (const geometry::Cell m : cells) {
          std::vector<geometry::Cell> moved;
          for (const geometry::Cell c : cells) moved.push_back({c.x - m.x, c.y - m.y});
          out.emplace_back(std::move(moved));
        }
      });
  return out;
}

}  // namespace

TEST_CASE("a test rule set is found by name but not listed with the built-ins") {
  CHECK(findRuleSet(kName) == &kEastNorth);
  CHECK(&ruleSetNamed(kName) == &kEastNorth);
  for (const RuleSetInfo& r : ruleSets()) CHECK(r.name != kName);
  CHECK_THROWS(addTestRuleSet(test::eastNorthRuleSet()));  // the name is taken
  CHECK(circuitSupports(kName));
  CHECK_FALSE(circuitSupports(kName + ":1A"));  // it takes no variant
  const std::vector<std::string> promela = promelaRuleNames();
  CHECK(std::find(promela.begin(), promela.end(), kName) != promela.end());
}

TEST_CASE("a rule set that states no symmetry is reduced by the identity alone") {
  // The rule is chiral: the default must not hand it the square's eight symmetries.
  const std::vector<geometry::Symmetry> group = invariantSymmetries(kEastNorth, "");
  REQUIRE(group.size() == 1);
  CHECK(group[0] == geometry::Symmetry());
  // On the 2x2 square (symmetric under a reflection through the marker's diagonal) --symmetry
  // finds nothing to reduce by, where row finds that reflection.
  const geometry::ShapeMap square = geometry::parseShape("##\nM#\n", "square");
  const auto rules = kEastNorth.make(square, "");
  CHECK(symmetryFor(square, kEastNorth, "", *rules).group.size() == 1);
  const auto row = ruleSetNamed("row").make(square, "");
  CHECK(symmetryFor(square, ruleSetNamed("row"), "", *row).group.size() == 2);
}

TEST_CASE("induction proves the test rule set on a bar") {
  const geometry::ShapeMap bar = geometry::parseShape("M#####\n", "bar");
  REQUIRE(explicitly(bar).verdict == Verdict::Correct);
  Deadline d(60);
  const InductionResult r = proveByInduction(buildCircuit(bar, kName), bar, d);
  CHECK(r.status == InductionResult::Status::Proved);
  SymbolicOptions options;
  options.timeLimitSeconds = 60;
  const SymbolicOutcome o = verifySymbolically(bar, kName, "induction", options);
  CHECK(o.verdict == Verdict::Correct);
  CHECK(o.engine == "induction");
  // With its marker in the middle the bar's western part is unreachable: a dead end.
  const geometry::ShapeMap mid = geometry::parseShape("##M###\n", "bar");
  CHECK(explicitly(mid).verdict == Verdict::Counterexample);
  Deadline d2(60);
  CHECK(proveByInduction(buildCircuit(mid, kName), mid, d2).status !=
        InductionResult::Status::Proved);
}

TEST_CASE("the symbolic engines agree with explicit search on the test rule set") {
  // Every design of up to 5 cells with every marker (holes need more), and the library's
  // designs of up to 12 cells: the verdict agrees, and a symbolic counterexample replays to a
  // violation with as many attachments as the explicit shortest one.
  std::vector<geometry::ShapeMap> designs = smallDesigns(5);
  for (const char* f : {"shapes/paper/square-06.shape", "shapes/adversarial/plus-cross.shape"}) {
    const geometry::ShapeMap d = geometry::readShapeFile(test::sourcePath(f));
    if (d.size() <= 12) designs.push_back(d);
  }
  designs.push_back(geometry::parseShape("###\n#.#\nM##\n", "ring"));  // a hole
  std::size_t proofs = 0, counterexamples = 0;
  for (const geometry::ShapeMap& design : designs) {
    const Verification e = explicitly(design);
    REQUIRE(e.verdict != Verdict::Incomplete);
    SymbolicOptions options;
    options.timeLimitSeconds = 60;
    const SymbolicOutcome o = verifySymbolically(design, kName, "symbolic", options);
    INFO("design of " << design.size() << " cells, engine " << o.engine << ": " << o.reason);
    REQUIRE(o.verdict == e.verdict);
    if (o.verdict == Verdict::Correct) {
      ++proofs;
      continue;
    }
    ++counterexamples;
    const ReplayResult r = replay(design, *kEastNorth.make(design, ""), o.trace);
    CHECK_FALSE(r.refused);
    CHECK_FALSE(r.violations.empty());
    CHECK(o.trace.size() == e.counterexample->trace.size());
  }
  CHECK(proofs > 0);
  CHECK(counterexamples > 0);
}

TEST_CASE("the AIGER export of the test rule set parses") {
  const geometry::ShapeMap design = geometry::parseShape("###\n#.#\nM##\n", "ring");
  const Circuit c = buildCircuit(design, kName);
  CHECK(c.rules == kName);
  CHECK_FALSE(c.protocol);
  CHECK_FALSE(c.overApproximate);
  const std::string text = c.aig.toAiger(false, "rules " + kName + "\n");
  // aag M I L O A, then I input lines, L latch lines (literal, next), O outputs, A and gates
  // (lhs rhs0 rhs1) whose operands are smaller than their left side; every literal within 2M+1.
  std::istringstream in(text);
  std::string magic;
  std::size_t m = 0, inputs = 0, latches = 0, outputs = 0, ands = 0;
  in >> magic >> m >> inputs >> latches >> outputs >> ands;
  REQUIRE(magic == "aag");
  CHECK(m == inputs + latches + ands);
  CHECK(latches == design.size() - 1);  // one per cell but the marker, no face latches
  CHECK(outputs == 1);
  const auto literal = [&](std::size_t l) { CHECK(l <= 2 * m + 1); };
  std::size_t l = 0, next = 0, a = 0, b = 0;
  for (std::size_t i = 0; i < inputs; ++i) {
    REQUIRE(in >> l);
    CHECK(l == 2 * (i + 1));
  }
  for (std::size_t i = 0; i < latches; ++i) {
    REQUIRE(in >> l >> next);
    CHECK(l == 2 * (inputs + i + 1));
    literal(next);
  }
  for (std::size_t i = 0; i < outputs; ++i) {
    REQUIRE(in >> l);
    literal(l);
  }
  for (std::size_t i = 0; i < ands; ++i) {
    REQUIRE(in >> l >> a >> b);
    CHECK(l == 2 * (inputs + latches + i + 1));
    CHECK(a < l);
    CHECK(b < l);
  }
  // ABC (which the symbolic tests need anyway) reads the binary form, as the PDR engine hands it
  // over, and counts the same latches.
  const std::string base = "/tmp/cairn_plugin_" + std::to_string(::getpid());
  std::ofstream(base + ".aig", std::ios::binary) << c.aig.toAiger(true, "rules " + kName + "\n");
  const int status = std::system(
      ("berkeley-abc -c 'read_aiger " + base + ".aig; print_stats' >" + base + ".log 2>&1")
          .c_str());
  const std::string log = test::slurp(base + ".log");
  std::filesystem::remove(base + ".aig");
  std::filesystem::remove(base + ".log");
  INFO(log);
  CHECK(status == 0);
  std::smatch lat;
  REQUIRE(std::regex_search(log, lat, std::regex(R"(lat =\s*(\d+))")));
  CHECK(std::stoul(lat[1].str()) == latches);
}

TEST_CASE("SPIN accepts the Promela model of the test rule set and agrees with cairn",
          "[promela][spin]") {
  // spin and cc are required, as for tests/test_promela.cpp.
  for (const char* text : {"M#####\n", "###\n#.#\nM##\n", "##\n##\nM#\n"}) {
    const geometry::ShapeMap design = geometry::parseShape(text, "design");
    const Verification e = explicitly(design, true);
    char pattern[] = "/tmp/cairn_plugin_XXXXXX";
    REQUIRE(::mkdtemp(pattern) != nullptr);
    const std::string dir = pattern;
    std::ofstream(dir + "/model.pml") << exportPromela(design, kName);
    const std::string cd = "cd '" + dir + "' && ";
    const int spin = std::system((cd + "spin -a model.pml >spin.log 2>&1").c_str());
    const int cc =
        std::system((cd + "cc -O0 -DNOREDUCE -DSAFETY -o pan pan.c >cc.log 2>&1").c_str());
    const int pan = std::system((cd + "./pan -c0 -m100000 -w16 >pan.log 2>&1").c_str());
    const std::string log = test::slurp(dir + "/pan.log");
    std::filesystem::remove_all(dir);
    REQUIRE(spin == 0);
    REQUIRE(cc == 0);
    REQUIRE(pan == 0);
    std::smatch stored, errors;
    REQUIRE(std::regex_search(log, stored, std::regex(R"((\d+) states, stored)")));
    REQUIRE(std::regex_search(log, errors, std::regex(R"(errors: (\d+))")));
    CHECK(std::stoull(stored[1].str()) == e.stats.states + kPromelaStateOffset);
    const auto& v = e.stats.violations;
    CHECK(std::stoull(errors[1].str()) == v[0] + v[1] + v[2]);
    CHECK((e.verdict == Verdict::Counterexample) == (v[0] + v[1] + v[2] > 0));
  }
}

TEST_CASE("the test rule set's induction certificate checks, and a tampered one is refused") {
  // What `verify --certificate` writes and `check-certificate` reads (Invariant.h), for a rule
  // set that only this test registers: the text round trip, the rule set named in it, and the
  // checker's three questions, then the same with a clause the first east step falsifies.
  const geometry::ShapeMap bar = geometry::parseShape("M#####\n", "bar");
  const Circuit circuit = buildCircuit(bar, kName);
  Deadline d(60);
  const InductionResult proof = proveByInduction(circuit, bar, d);
  REQUIRE(proof.status == InductionResult::Status::Proved);
  const std::string text = writeCertificate(bar, kName, proof.invariant);
  const ParsedCertificate cert = parseCertificate(text, bar);
  CHECK(cert.rules == kName);
  CHECK(cert.invariant.clauses.size() == proof.invariant.clauses.size());
  Deadline dc(60);
  const CertificateCheck ok = checkInvariant(circuit, bar, cert.invariant, dc);
  CHECK(ok.holds);
  CHECK(ok.failed.empty());

  // "(1, 0) is empty" holds for the marker alone; attaching (1, 0), the only first step, breaks it.
  std::string tampered = text;
  const std::size_t end = tampered.rfind("end ");
  REQUIRE(end != std::string::npos);
  tampered = tampered.substr(0, end) + "clause !1,0\nend " +
             std::to_string(proof.invariant.defs.size()) + " " +
             std::to_string(proof.invariant.clauses.size() + 1) + "\n";
  const ParsedCertificate bad = parseCertificate(tampered, bar);
  Deadline db(60);
  const CertificateCheck refused = checkInvariant(circuit, bar, bad.invariant, db);
  CHECK_FALSE(refused.holds);
  CHECK(refused.failed == "step");
  REQUIRE(refused.clause);
  CHECK(*refused.clause == proof.invariant.clauses.size());
  REQUIRE(refused.site);
  CHECK(*refused.site == geometry::Cell{1, 0});
  // The same text with the end line's count left as it was is refused as malformed.
  const std::string miscounted = text.substr(0, end) + "clause !1,0\n" + text.substr(end);
  CHECK_THROWS_AS(parseCertificate(miscounted, bar), InputError);
}
