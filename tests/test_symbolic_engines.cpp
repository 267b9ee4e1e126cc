// The symbolic engines against the explicit one, and certificates.
//
// Agreement: on every library and adversarial design of at most 30 cells (explicit search takes
// milliseconds there; 30 also keeps ABC's PDR quick; 8 for alg2 and alg2-fixed, whose face
// latches make PDR slower: all designs up to 16 cells took 73 and 108 s), for every rule set with a circuit, the
// symbolic verdict (induction, then the PDR/BMC portfolio) equals the explicit one, and every
// symbolic counterexample replays under the explicit rule set to a violation, with as many
// attachments as the explicit shortest counterexample.

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "tests/CliRunner.h"
#include "geometry/Polyominoes.h"
#include "tests/ShapeLibrary.h"
#include "verifier/CompactSearch.h"
#include "verifier/Explorer.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"
#include "verifier/symbolic/Engine.h"
#include "verifier/symbolic/Induction.h"
#include "verifier/symbolic/Invariant.h"

using namespace cairn;
using namespace cairn::verifier;
using namespace cairn::verifier::symbolic;

namespace {

void agreeOnLibrary(const std::string& rules, std::size_t maxCells = 30) {
  std::size_t designs = 0, proofs = 0, counterexamples = 0;
  for (const std::string& file : test::shapeFiles("shapes")) {
    const geometry::ShapeMap design = geometry::readShapeFile(file);
    if (design.size() > maxCells || design.size() < 2) continue;
    INFO(file << " under " << rules);
    const auto ruleSet = ruleSetNamed(rules).make(design, "");
    SearchOptions search;
    search.threads = 1;
    const Verification explicitResult = explore(design, *ruleSet, rules, search);
    REQUIRE(explicitResult.verdict != Verdict::Incomplete);
    SymbolicOptions options;
    options.timeLimitSeconds = 60;
    const SymbolicOutcome o = verifySymbolically(design, rules, "symbolic", options);
    INFO("engine " << o.engine << ": " << o.reason);
    REQUIRE(o.verdict == explicitResult.verdict);
    ++designs;
    if (o.verdict == Verdict::Correct) {
      ++proofs;
      continue;
    }
    ++counterexamples;
    const ReplayResult r = replay(design, *ruleSet, o.trace);
    CHECK_FALSE(r.refused);
    CHECK_FALSE(r.violations.empty());
    CHECK(o.trace.size() == explicitResult.counterexample->trace.size());
  }
  CHECK(designs > (maxCells > 16 ? 40u : 5u));
  CHECK(proofs + counterexamples == designs);
}

Invariant withoutClause(const Invariant& inv, std::size_t j) {
  Invariant out = inv;
  out.clauses.erase(out.clauses.begin() + static_cast<std::ptrdiff_t>(j));
  return out;
}

}  // namespace

TEST_CASE("symbolic verdicts equal the explicit ones on the library: adjacent") {
  agreeOnLibrary("adjacent");
}
TEST_CASE("symbolic verdicts equal the explicit ones on the library: physical") {
  agreeOnLibrary("physical");
}
TEST_CASE("symbolic verdicts equal the explicit ones on the library: row") {
  agreeOnLibrary("row");
}
TEST_CASE("symbolic verdicts equal the explicit ones on the library: alg2") {
  agreeOnLibrary("alg2", 8);
}
TEST_CASE("symbolic verdicts equal the explicit ones on the library: alg2-fixed") {
  agreeOnLibrary("alg2-fixed", 8);
}

TEST_CASE("induction proves row on squares and never proves a rule set with a counterexample") {
  for (const char* f : {"shapes/paper/square-06.shape", "shapes/squares-centre/square-07.shape"}) {
    const geometry::ShapeMap design = geometry::readShapeFile(test::sourcePath(f));
    Deadline d(60);
    const InductionResult r = proveByInduction(buildCircuit(design, "row"), design, d);
    CHECK(r.status == InductionResult::Status::Proved);
    Deadline d2(60);
    const InductionResult p = proveByInduction(buildCircuit(design, "physical"), design, d2);
    CHECK(p.status == InductionResult::Status::NotProved);
  }
}

TEST_CASE("induction never proves a rule set that explicit search refutes: library and sweep") {
  // The templates and the simulation filter only choose candidates; Houdini and the final query
  // decide. Here that choice is checked end to end against explicit search: every library design
  // of at most 40 cells with its marker, and every polyomino of up to 8 cells (holes from 7) with
  // every marker. A proof where explicit search finds a counterexample would be a soundness bug;
  // the counts show the sweep meets both verdicts.
  std::vector<geometry::ShapeMap> designs;
  for (const std::string& file : test::shapeFiles("shapes")) {
    geometry::ShapeMap design = geometry::readShapeFile(file);
    if (design.size() >= 2 && design.size() <= 40) designs.push_back(std::move(design));
  }
  const std::size_t library = designs.size();
  CHECK(library > 40);
  for (int n = 2; n <= 8; ++n)
    geometry::forEachFreePolyomino(n, geometry::HoleClass::All,
                                   [&](const std::vector<geometry::Cell>& cells) {
                                     for (const geometry::Cell m : cells) {
                                       std::vector<geometry::Cell> rel;
                                       for (const geometry::Cell c : cells)
                                         rel.push_back({c.x - m.x, c.y - m.y});
                                       designs.emplace_back(rel);
                                     }
                                   });
  for (const char* rules : {"row", "physical", "adjacent", "alg2", "alg2-fixed"}) {
    INFO(rules);
    std::size_t refuted = 0, proved = 0, both = 0;
    for (std::size_t k = 0; k < designs.size(); ++k) {
      const geometry::ShapeMap& design = designs[k];
      const auto ruleSet = ruleSetNamed(rules).make(design, "");
      SearchOptions search;
      search.threads = 1;
      const Verification v = exploreCompact(design, *ruleSet, rules, search);
      REQUIRE(v.verdict != Verdict::Incomplete);
      Deadline d(60);
      const InductionResult r = proveByInduction(buildCircuit(design, rules), design, d);
      INFO("design " << k << " of " << design.size() << " cells: " << r.reason);
      REQUIRE(r.status != InductionResult::Status::Limit);
      const bool isProved = r.status == InductionResult::Status::Proved;
      if (v.verdict == Verdict::Counterexample) {
        INFO((k < library ? "library design " : "sweep design ") << k << " of " << design.size()
                                                                 << " cells");
        CHECK_FALSE(isProved);
        ++refuted;
      } else {
        proved += isProved;
        ++both;
      }
    }
    CHECK(refuted > 0);
    CHECK(proved > 100);
    CHECK(both >= proved);
  }
}

TEST_CASE("induction proves the block protocols on small squares with face-state clauses") {
  // Face candidates tie each face state to its site's side neighbours and run (the row
  // criterion's inputs); on squares the literal protocol and the fixed one are both correct.
  const geometry::ShapeMap design =
      geometry::readShapeFile(test::sourcePath("shapes/paper/square-03.shape"));
  for (const char* rules : {"alg2", "alg2-fixed"}) {
    INFO(rules);
    const Circuit circuit = buildCircuit(design, rules);
    Deadline d(60);
    const InductionResult r = proveByInduction(circuit, design, d);
    REQUIRE(r.status == InductionResult::Status::Proved);
    const std::string text = writeCertificate(design, rules, r.invariant);
    CHECK(text.find(":east:") != std::string::npos);
    const ParsedCertificate parsed = parseCertificate(text, design);
    CHECK(checkInvariant(circuit, design, parsed.invariant, d).holds);
    // A face clause turned round (a block's east face toward an empty site is done) fails.
    Invariant wrong = parsed.invariant;
    wrong.clauses.push_back({wrong.cell(static_cast<std::size_t>(design.indexOf({0, 0})), true),
                             wrong.faceBit(static_cast<std::size_t>(design.indexOf({0, 0})),
                                           geometry::Direction::East, 1)});
    const CertificateCheck w = checkInvariant(circuit, design, wrong, d);
    CHECK_FALSE(w.holds);
    CHECK(w.failed == "initial");
  }
  // alg2 has counterexamples on the L-tromino: never proved.
  const geometry::ShapeMap l({{0, 0}, {0, 1}, {1, 1}});
  Deadline d(60);
  CHECK(proveByInduction(buildCircuit(l, "alg2"), l, d).status != InductionResult::Status::Proved);
}

TEST_CASE("certificates: the proof checks, tampered ones fail with the clause and a state") {
  const geometry::ShapeMap design =
      geometry::readShapeFile(test::sourcePath("shapes/paper/square-05.shape"));
  const Circuit circuit = buildCircuit(design, "row");
  Deadline d(60);
  const InductionResult r = proveByInduction(circuit, design, d);
  REQUIRE(r.status == InductionResult::Status::Proved);
  const std::string text = writeCertificate(design, "row", r.invariant);
  const ParsedCertificate parsed = parseCertificate(text, design);
  CHECK(parsed.invariant.clauses.size() == r.invariant.clauses.size());
  CHECK(checkInvariant(circuit, design, parsed.invariant, d).holds);

  // A dropped clause: the rest no longer proves it (the clauses of this invariant are not
  // redundant: without one, a state the dropped clause excluded is let in, and either a step
  // from it falsifies another clause or it is bad itself).
  std::optional<std::size_t> breaking;
  for (std::size_t j = 0; j < parsed.invariant.clauses.size() && !breaking; ++j) {
    const CertificateCheck c = checkInvariant(circuit, design, withoutClause(parsed.invariant, j), d);
    if (!c.holds) {
      breaking = j;
      CHECK((c.failed == "step" || c.failed == "bad"));
      CHECK_FALSE(c.state.empty());
    }
  }
  REQUIRE(breaking);
  // A clause true initially but not inductive: (1, 0) never holds a block.
  Invariant stronger = parsed.invariant;
  stronger.clauses.push_back({stronger.cell(static_cast<std::size_t>(design.indexOf({1, 0})), true)});
  const CertificateCheck st = checkInvariant(circuit, design, stronger, d);
  CHECK_FALSE(st.holds);
  CHECK(st.failed == "step");
  CHECK(st.clause == stronger.clauses.size() - 1);
  CHECK(st.site == geometry::Cell{1, 0});
  // A wrong clause that excludes the initial state.
  Invariant wrong = parsed.invariant;
  wrong.clauses.push_back({wrong.cell(static_cast<std::size_t>(design.indexOf({1, 0})))});
  const CertificateCheck w = checkInvariant(circuit, design, wrong, d);
  CHECK_FALSE(w.holds);
  CHECK(w.failed == "initial");
  CHECK(w.clause == wrong.clauses.size() - 1);
  // No clauses at all: inductive and initial, but it allows bad states.
  Invariant empty;
  empty.cells = design.size();
  const CertificateCheck e = checkInvariant(circuit, design, empty, d);
  CHECK_FALSE(e.holds);
  CHECK(e.failed == "bad");

  // The same through the CLI: exit 0, then 1 naming the line, then 2 for another design.
  const std::string shape = "'" + test::sourcePath("shapes/paper/square-05.shape") + "'";
  const std::string good = "/tmp/cairn_cert_good_" + std::to_string(::getpid());
  const std::string bad = "/tmp/cairn_cert_bad_" + std::to_string(::getpid());
  auto vr = test::runCairn("verify " + shape + " --rules row --engine induction --json --certificate " + good);
  REQUIRE(vr.exitCode == 0);
  const auto doc = nlohmann::json::parse(vr.out);
  CHECK(doc["engine"] == "induction");
  CHECK(doc["states"].is_null());
  CHECK(doc["invariant_clauses"] == r.invariant.clauses.size());
  CHECK(test::runCairn("check-certificate " + shape + " --rules row " + good).exitCode == 0);
  // Drop the breaking clause's line from the file (and count one clause less on the end line).
  std::string lines = test::slurp(good), kept;
  std::size_t clauseNo = 0;
  std::istringstream in(lines);
  const std::string endLine = "end " + std::to_string(parsed.invariant.defs.size()) + " ";
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("clause", 0) == 0 && clauseNo++ == *breaking) continue;
    if (line.rfind("end ", 0) == 0) line = endLine + std::to_string(clauseNo - 1);
    kept += line + "\n";
  }
  // One more clause, before the end line.
  const auto withClause = [&](const std::string& terms) {
    return lines.substr(0, lines.rfind("end ")) + "clause " + terms + "\n" + endLine +
           std::to_string(parsed.invariant.clauses.size() + 1) + "\n";
  };
  std::ofstream(bad) << kept;
  const auto br = test::runCairn("check-certificate " + shape + " --rules row " + bad);
  CHECK(br.exitCode == 1);
  CHECK(br.out.find("does not hold") != std::string::npos);
  std::ofstream(bad) << withClause("!1,0");
  const auto nr = test::runCairn("check-certificate " + shape + " --rules row " + bad);
  CHECK(nr.exitCode == 1);
  CHECK(nr.out.find("is not preserved: attaching at (1, 0)") != std::string::npos);
  std::ofstream(bad) << withClause("2,0");
  const auto ir = test::runCairn("check-certificate " + shape + " --rules row " + bad);
  CHECK(ir.exitCode == 1);
  CHECK(ir.out.find("false for the marker alone") != std::string::npos);
  const std::string other = "'" + test::sourcePath("shapes/paper/square-06.shape") + "'";
  CHECK(test::runCairn("check-certificate " + other + " --rules row " + good).exitCode == 2);
  CHECK(test::runCairn("check-certificate " + shape + " --rules physical " + good).exitCode == 2);
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

TEST_CASE("verify --engine pdr gives a replayable counterexample, export-aiger writes AIGER") {
  const std::string shape = "'" + test::sourcePath("shapes/paper/square-08.shape") + "'";
  const auto r = test::runCairn("verify " + shape + " --rules physical --engine pdr --json");
  REQUIRE(r.exitCode == 1);
  const auto doc = nlohmann::json::parse(r.out);
  CHECK(doc["verdict"] == "counterexample");
  CHECK(doc["states"].is_null());
  std::string trace;
  for (const auto& c : doc["counterexample"]["trace"])
    trace += std::to_string(c[0].get<int>()) + "," + std::to_string(c[1].get<int>()) + " ";
  const auto rp =
      test::runCairn("replay " + shape + " --rules physical --json --trace '" + trace + "'");
  CHECK(rp.exitCode == 1);
  const auto replayed = nlohmann::json::parse(rp.out);
  CHECK(replayed["refused"].is_null());
  CHECK_FALSE(replayed["violations"].empty());
  const auto ex = test::runCairn("export-aiger " + shape + " --rules row");
  CHECK(ex.exitCode == 0);
  CHECK(ex.out.rfind("aag ", 0) == 0);
  CHECK(test::runCairn("export-aiger " + shape + " --rules alg1").exitCode == 0);
  // Induction alone cannot prove physical (it has counterexamples): incomplete, and the limit
  // is the engine's method, not a budget (SPEC §4.1).
  const auto in = test::runCairn("verify " + shape + " --rules physical --engine induction --json");
  CHECK(in.exitCode == 3);
  const auto indoc = nlohmann::json::parse(in.out);
  CHECK(indoc["verdict"] == "incomplete");
  CHECK(indoc["limit"] == "engine");
  CHECK(indoc["limit_detail"]["engine"] == "induction");
  CHECK_FALSE(indoc["limit_detail"].contains("option"));
  CHECK(indoc["reason"].get<std::string>().find("induction could not prove it") == 0);
  const auto it = test::runCairn("verify " + shape + " --rules physical --engine induction");
  CHECK(it.exitCode == 3);
  CHECK(it.out.find("stopped by the engine's method") != std::string::npos);
  // Explicit output keeps its shape, with the engine named.
  const auto e = test::runCairn("verify " + shape + " --rules row --engine explicit --json --max-states 1000");
  CHECK(nlohmann::json::parse(e.out)["engine"] == "explicit");
}
