// Certificates (verifier/symbolic/Invariant.h): what `verify --certificate` writes,
// `check-certificate` accepts, on every valid library design and on designs whose cells lie on
// every side of the marker (negative coordinates); and every tampered certificate is refused,
// with exit 1 (it does not hold) or 2 (malformed), naming the line and saying why.

#include <unistd.h>

#include <cadical.hpp>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/ShapeParser.h"
#include "geometry/ShapeWriter.h"
#include "tests/CliRunner.h"
#include "tests/ShapeLibrary.h"
#include "verifier/Explorer.h"
#include "verifier/RuleSet.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Induction.h"
#include "verifier/symbolic/Invariant.h"
#include "verifier/symbolic/SiteSplit.h"

using namespace cairn;
using namespace cairn::verifier::symbolic;

namespace {

std::string scratch(const std::string& what) {
  return "/tmp/cairn_cert_" + std::to_string(::getpid()) + "_" + what;
}

std::string shellQuoted(const std::string& path) { return "'" + path + "'"; }

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

// `verify FILE --rules R --engine induction --certificate C`, then `check-certificate`: both
// exit 0. Returns whether verify proved it (exit 0); a proof whose certificate is refused fails.
bool roundTrip(const std::string& shape, const std::string& rules, const std::string& extra = "") {
  const std::string cert = scratch("roundtrip.cert");
  std::remove(cert.c_str());
  const auto v = test::runCairn("verify " + shellQuoted(shape) + " --rules " + rules + extra +
                                " --engine induction --time-limit 120 --certificate " + cert);
  INFO("verify: " << v.out << v.err);
  if (v.exitCode != 0) return false;
  const auto c = test::runCairn("check-certificate " + shellQuoted(shape) + " --rules " + rules +
                                extra + " " + cert);
  INFO("check-certificate: " << c.out << c.err);
  CHECK(c.exitCode == 0);
  CHECK(c.out.find("the certificate holds") != std::string::npos);
  std::remove(cert.c_str());
  return true;
}

// A comb: a spine along the south, teeth two wide going north, with the marker on the cell
// (mx, my) of the grid below (the cell at column mx of row my, counting from the north-west).
std::string combText(std::size_t mx, std::size_t my) {
  std::vector<std::string> rows = {"##..##..##", "##..##..##", "##..##..##", "##########",
                                   "##########"};
  rows[my][mx] = 'M';
  std::string text = "name = comb\n";
  for (const std::string& r : rows) text += r + "\n";
  return text;
}

}  // namespace

TEST_CASE("certificates round-trip on every valid library design: row") {
  // Up to 512 cells: the 40 x 40 square (1,600 cells) takes a minute to prove and half a minute
  // to check on a quiet machine, past the 120 s limit on a busy one; bench/library_table.py
  // round-trips it (shapes/README.md).
  std::size_t proved = 0, undecided = 0;
  for (const test::LibraryShape& s : test::validLibraryShapes("shapes", 512)) {
    INFO(s.path);
    if (test::headerValue(test::slurp(s.path), "row-induction") == "incomplete") {
      // A design whose header says today's templates leave row undecided on it: induction stops
      // with limit `engine` (it never claims a counterexample); a proof must round-trip.
      const auto v = test::runCairn("verify " + shellQuoted(s.path) +
                                    " --rules row --engine induction --time-limit 120 --json");
      INFO(v.out << v.err);
      if (v.exitCode == 0) {
        CHECK(roundTrip(s.path, "row"));
        ++proved;
        continue;
      }
      REQUIRE(v.exitCode == 3);
      CHECK(nlohmann::json::parse(v.out)["limit"] == "engine");
      ++undecided;
      continue;
    }
    // Induction proves row on every other valid library design (Induction.h); each certificate
    // checks.
    CHECK(roundTrip(s.path, "row"));
    ++proved;
  }
  CHECK(proved > 80u);
  CHECK(undecided <= 2u);
}

TEST_CASE("certificates round-trip wherever induction proves the other rule sets") {
  // The block protocols' face candidates make induction slow past a few dozen cells
  // (bench/RESULTS.md): up to 25 cells for them, 64 for adjacent and physical, which are proved
  // only on the few designs where they are correct.
  std::map<std::string, std::size_t> proofs;
  for (const auto& [rules, maxCells] : std::vector<std::pair<std::string, std::size_t>>{
           {"adjacent", 64}, {"physical", 64}, {"alg2", 25}, {"alg2-fixed", 25}}) {
    for (const test::LibraryShape& s : test::validLibraryShapes("shapes", maxCells)) {
      INFO(s.path << " under " << rules);
      const Circuit circuit = buildCircuit(s.design, rules);
      Deadline d(120);
      const InductionResult r = proveByInduction(circuit, s.design, d);
      REQUIRE(r.status != InductionResult::Status::Limit);
      if (r.status != InductionResult::Status::Proved) continue;
      ++proofs[rules];
      // Through the text, as the commands do.
      const std::string text = writeCertificate(s.design, rules, r.invariant);
      const ParsedCertificate parsed = parseCertificate(text, s.design);
      CHECK(parsed.rules == rules);
      CHECK(parsed.invariant.clauses.size() == r.invariant.clauses.size());
      Deadline d2(120);
      const CertificateCheck c = checkInvariant(circuit, s.design, parsed.invariant, d2);
      INFO("failed: " << c.failed << " clause " << (c.clause ? *c.clause : 0));
      CHECK(c.holds);
    }
  }
  // Both protocols are proved on small squares, both baselines on the designs of 1-2 cells.
  CHECK(proofs["alg2"] >= 5u);
  CHECK(proofs["alg2-fixed"] >= 5u);
  CHECK(proofs["adjacent"] >= 2u);
  CHECK(proofs["physical"] >= 2u);
}

TEST_CASE("certificates round-trip with the marker on every side of the design's centre") {
  // The comb with its marker in each corner region and in the middle: cells lie west, east,
  // south and north of the marker, so both coordinates take negative values. Through
  // verify --marker as well, which check-certificate must be given too.
  const std::string shape = scratch("comb.shape");
  std::size_t proved = 0;
  for (const auto& [mx, my] : std::vector<std::pair<std::size_t, std::size_t>>{
           {9, 0}, {8, 4}, {0, 0}, {5, 3}, {1, 4}, {9, 4}, {4, 4}}) {
    INFO("marker at column " << mx << ", row " << my);
    writeFile(shape, combText(mx, my));
    const geometry::ShapeMap design = geometry::readShapeFile(shape);
    verifier::SearchOptions search;
    search.threads = 1;
    const verifier::Verification explicitResult =
        verifier::explore(design, *verifier::ruleSetNamed("row").make(design, ""), "row", search);
    REQUIRE(explicitResult.verdict != verifier::Verdict::Incomplete);
    const bool proof = roundTrip(shape, "row");
    // Induction never proves what explicit search refutes; here it proves every correct one.
    CHECK(proof == (explicitResult.verdict == verifier::Verdict::Correct));
    proved += proof;
  }
  CHECK(proved >= 5u);
  // The marker moved by --marker to the comb's north-east tooth: x and y of most cells < 0.
  writeFile(shape, combText(0, 4));
  CHECK(roundTrip(shape, "row", " --marker 9,4"));
  const geometry::ShapeMap moved = geometry::readShapeFile(shape).withMarkerAt({9, 4});
  CHECK(moved.bounds().minX == -9);
  CHECK(moved.bounds().minY == -4);
  // Without the same --marker the certificate names another design, and the message says so.
  const std::string cert = scratch("moved.cert");
  REQUIRE(test::runCairn("verify " + shellQuoted(shape) +
                         " --rules row --marker 9,4 --engine induction --certificate " + cert)
              .exitCode == 0);
  const auto unmoved =
      test::runCairn("check-certificate " + shellQuoted(shape) + " --rules row " + cert);
  CHECK(unmoved.exitCode == 2);
  CHECK(unmoved.err.find(":5:8: the certificate was made for another design") != std::string::npos);
  CHECK(unmoved.err.find("needs the same --marker") != std::string::npos);
  std::remove(cert.c_str());
  // The default design, the one of the report: cells west of the marker.
  CHECK(roundTrip(test::sourcePath("shapes/default.shape"), "row"));
  std::remove(shape.c_str());
}

namespace {

// The default design's row certificate and, for the tampering cases, the index of a clause the
// proof needs and of a literal whose flip breaks it.
struct Tamperable {
  std::string shape = test::sourcePath("shapes/default.shape");
  geometry::ShapeMap design = geometry::readShapeFile(test::sourcePath("shapes/default.shape"));
  std::string text;
  std::vector<std::string> lines;
  std::vector<std::size_t> clauseLines;  // 0-based indices into lines
};

Tamperable defaultCertificate() {
  Tamperable t;
  const std::string cert = scratch("default.cert");
  const auto v = test::runCairn("verify " + shellQuoted(t.shape) +
                                " --rules row --engine induction --certificate " + cert);
  REQUIRE(v.exitCode == 0);
  t.text = test::slurp(cert);
  std::remove(cert.c_str());
  t.lines = linesOf(t.text);
  for (std::size_t i = 0; i < t.lines.size(); ++i)
    if (t.lines[i].rfind("clause ", 0) == 0) t.clauseLines.push_back(i);
  REQUIRE(t.clauseLines.size() > 10);
  return t;
}

struct Checked {
  int exitCode;
  std::string out, err;
};

Checked check(const Tamperable& t, const std::string& text, const std::string& rules = "row") {
  const std::string cert = scratch("tampered.cert");
  writeFile(cert, text);
  const auto r = test::runCairn("check-certificate " + shellQuoted(t.shape) + " --rules " + rules +
                                " " + cert);
  std::remove(cert.c_str());
  return {r.exitCode, r.out, r.err};
}

// The end line for `lines` as they now are.
std::vector<std::string> withEndRecounted(std::vector<std::string> lines) {
  std::size_t defs = 0, clauses = 0;
  for (const std::string& l : lines) {
    defs += l.rfind("def ", 0) == 0;
    clauses += l.rfind("clause ", 0) == 0;
  }
  for (std::string& l : lines)
    if (l.rfind("end ", 0) == 0) l = "end " + std::to_string(defs) + " " + std::to_string(clauses);
  return lines;
}

}  // namespace

TEST_CASE("check-certificate refuses tampered certificates, naming the line and why") {
  const Tamperable t = defaultCertificate();
  REQUIRE(t.lines[0] == "cairn-certificate 2");
  REQUIRE(check(t, t.text).exitCode == 0);
  const Circuit circuit = buildCircuit(t.design, "row");
  const ParsedCertificate parsed = parseCertificate(t.text, t.design);

  SECTION("a clause the proof needs, dropped: exit 1 with the clause that fails") {
    // The first clause without which the rest is no proof (found with the library's checker).
    std::optional<std::size_t> needed;
    for (std::size_t j = 0; j < parsed.invariant.clauses.size() && !needed; ++j) {
      Invariant without = parsed.invariant;
      without.clauses.erase(without.clauses.begin() + static_cast<std::ptrdiff_t>(j));
      Deadline d(60);
      if (!checkInvariant(circuit, t.design, without, d).holds) needed = j;
    }
    REQUIRE(needed);
    std::vector<std::string> lines = t.lines;
    lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(t.clauseLines[*needed]));
    const Checked r = check(t, joined(withEndRecounted(lines)));
    CHECK(r.exitCode == 1);
    CHECK(r.out.find("the certificate does not hold") != std::string::npos);
    CHECK(std::regex_search(r.out, std::regex("the clause on line [0-9]+ \\(.*\\) is not "
                                              "preserved|has a (dead_end|blocked|trapped) "
                                              "violation")));
    CHECK(r.out.find("structure:") != std::string::npos);
    // The same file with the end line as written: refused as malformed, before any check.
    const Checked m = check(t, joined(lines));
    CHECK(m.exitCode == 2);
    const std::string defs = std::to_string(parsed.invariant.defs.size());
    CHECK(m.err.find("the 'end' line counts " + defs + " definitions and " +
                     std::to_string(t.clauseLines.size()) + " clauses, the file holds " + defs +
                     " and " + std::to_string(t.clauseLines.size() - 1)) != std::string::npos);
  }

  SECTION("a literal flipped: exit 1 naming a clause's line") {
    // Flip the first literal of every clause in turn ('!' added or removed) until the checker
    // refuses; a flip that leaves a valid invariant (none expected) is skipped.
    bool refused = false;
    for (std::size_t k = 0; k < t.clauseLines.size() && !refused; ++k) {
      std::vector<std::string> lines = t.lines;
      std::string& l = lines[t.clauseLines[k]];
      const std::size_t at = std::string("clause ").size();
      if (l[at] == '!')
        l.erase(at, 1);
      else
        l.insert(at, "!");
      const Checked r = check(t, joined(lines));
      REQUIRE(r.exitCode != 2);
      if (r.exitCode == 0) continue;
      refused = true;
      CHECK(r.exitCode == 1);
      CHECK(std::regex_search(r.out, std::regex("the clause on line [0-9]+ \\(.*\\) is (false for "
                                                "the marker alone|not preserved)|has a "
                                                "(dead_end|blocked|trapped) violation")));
      // Flipping a literal of a clause the marker alone satisfies only by that literal is
      // caught at the initial state, and the message names that very line.
      if (r.out.find("false for the marker alone") != std::string::npos)
        CHECK(r.out.find("line " + std::to_string(t.clauseLines[k] + 1) + " (") !=
              std::string::npos);
    }
    CHECK(refused);
  }

  SECTION("a cell renamed to one outside the design: exit 2 with line and column") {
    // Line 8 is "def d0 or -2,2 -1,2"; (-3, 2) is west of the design.
    std::vector<std::string> lines = t.lines;
    REQUIRE(lines[7] == "def d0 or -2,2 -1,2");
    lines[7] = "def d0 or -3,2 -1,2";
    const Checked r = check(t, joined(lines));
    CHECK(r.exitCode == 2);
    CHECK(r.err.find(":8:11: the cell -3,2 is not a design cell") != std::string::npos);
    // A cell of the design under another name is no error of form: the checker decides.
    lines[7] = "def d0 or 2,2 -1,2";
    CHECK(check(t, joined(lines)).exitCode != 2);
  }

  SECTION("a wrong design hash: exit 2 naming the line") {
    std::string text = t.text;
    const std::size_t at = text.find("design ") + 7;
    text[at] = text[at] == '0' ? '1' : '0';
    const Checked r = check(t, text);
    CHECK(r.exitCode == 2);
    CHECK(r.err.find(":5:8: the certificate was made for another design") != std::string::npos);
    // Another design altogether.
    const std::string cert = scratch("other.cert");
    writeFile(cert, t.text);
    const auto o = test::runCairn("check-certificate " +
                                  shellQuoted(test::sourcePath("shapes/paper/square-05.shape")) +
                                  " --rules row " + cert);
    std::remove(cert.c_str());
    CHECK(o.exitCode == 2);
    CHECK(o.err.find(":5:8: the certificate was made for another design") != std::string::npos);
  }

  SECTION("a wrong rule set: exit 2 for a mismatch, exit 1 when the rules line is changed") {
    const Checked mismatch = check(t, t.text, "physical");
    CHECK(mismatch.exitCode == 2);
    CHECK(mismatch.err.find(":6: the certificate is for the rule set 'row', not 'physical'") !=
          std::string::npos);
    std::string text = t.text;
    text.replace(text.find("rules row\n"), 10, "rules physical\n");
    const Checked r = check(t, text, "physical");
    CHECK(r.exitCode == 1);
    CHECK(r.out.find("the certificate does not hold") != std::string::npos);
  }

  SECTION("every clause dropped: exit 1 with a bad state of the first kind asked, blocked") {
    std::vector<std::string> lines;
    for (const std::string& l : t.lines)
      if (l.rfind("def ", 0) != 0 && l.rfind("clause ", 0) != 0) lines.push_back(l);
    const Checked r = check(t, joined(withEndRecounted(lines)));
    CHECK(r.exitCode == 1);
    CHECK(r.out.find("a state satisfying every clause has a blocked violation") !=
          std::string::npos);
  }

  SECTION("a truncated file: exit 2, at a line end or inside a line") {
    const std::size_t cut = t.text.find('\n', t.text.size() / 2) + 1;
    const Checked r = check(t, t.text.substr(0, cut));
    CHECK(r.exitCode == 2);
    CHECK(r.err.find("the file ends without the 'end' line: the certificate is truncated") !=
          std::string::npos);
    // Inside a cell term ("-2," of "-2,2"): malformed, with the line and column.
    const std::size_t inTerm = t.text.find("-2,2") + 3;
    const Checked m = check(t, t.text.substr(0, inTerm));
    CHECK(m.exitCode == 2);
    CHECK(m.err.find(":8:11: malformed cell '-2,'") != std::string::npos);
    CHECK(check(t, "").exitCode == 2);
  }

  SECTION("garbage and near misses: exit 2 with the reason") {
    const auto refused = [&](const std::string& text, const std::string& message) {
      INFO(text);
      const Checked r = check(t, text);
      CHECK(r.exitCode == 2);
      CHECK(r.err.find(message) != std::string::npos);
    };
    refused(std::string("\x7f"
                        "ELF\x02\x01\x01\0\0\0",
                        10),
            ":1:1: expected 'cairn-certificate 2' as the first line");
    refused("cairn-certificate 3\n", ":1:19: the certificate format version '3' is unknown");
    std::vector<std::string> lines = t.lines;
    lines[t.clauseLines[0]] += " !!0,0";
    refused(joined(lines), "' negates twice");
    lines = t.lines;
    // A name one past the last definition.
    const std::string undefined = "d" + std::to_string(parsed.invariant.defs.size());
    lines[t.clauseLines[0]] += " " + undefined;
    refused(joined(lines), "'" + undefined + "' is used before it is defined");
    lines = t.lines;
    lines[t.clauseLines[0]] += " 0,0:up:1";
    refused(joined(lines), "malformed face bit '0,0:up:1'");
    lines = t.lines;
    lines.push_back("clause 0,0");
    refused(joined(lines), "nothing but comments may follow the 'end' line");
    lines = t.lines;
    lines.insert(lines.begin() + 6, "rules row");
    refused(joined(lines), ":7:1: a second 'rules' line");
  }
}

TEST_CASE("a count of any length on the 'end' line is refused as a count, without overflow") {
  // Counts are gathered digit by digit: twenty digits pass 2^63, which a signed accumulator
  // overflowed on (undefined; the sanitizer build stops there).
  const Tamperable t = defaultCertificate();
  for (const std::string count : {"22222222222222222222", "9223372036854775808",
                                  "99999999999999999999999999999999999999"}) {
    std::vector<std::string> lines = t.lines;
    std::size_t end = lines.size();
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (lines[i].rfind("end ", 0) == 0) end = i;
    REQUIRE(end < lines.size());
    lines[end] = "end " + count + " 1";
    INFO(count);
    try {
      (void)parseCertificate(joined(lines), t.design);
      FAIL("accepted");
    } catch (const std::exception& e) {
      CHECK(std::string(e.what()).find("the 'end' line counts " + count + " definitions") !=
            std::string::npos);
    }
  }
}

TEST_CASE("version 1 certificates are read where the design decides every term") {
  // Version 1 is version 2 with '-' for '!' and without the end line.
  const auto asVersion1 = [](const std::string& v2) {
    std::string out;
    for (std::string line : linesOf(v2)) {
      if (line.rfind("end ", 0) == 0) continue;
      if (line == "cairn-certificate 2") line = "cairn-certificate 1";
      if (line[0] != '#')
        for (std::size_t i = 0; i < line.size(); ++i)
          if (line[i] == '!') line[i] = '-';
      out += line + "\n";
    }
    return out;
  };
  const auto v1Check = [&](const std::string& file) {
    const geometry::ShapeMap design = geometry::readShapeFile(test::sourcePath(file));
    Deadline d(60);
    const InductionResult r = proveByInduction(buildCircuit(design, "row"), design, d);
    REQUIRE(r.status == InductionResult::Status::Proved);
    const std::string cert = scratch("v1.cert");
    writeFile(cert, asVersion1(writeCertificate(design, "row", r.invariant)));
    const auto c = test::runCairn("check-certificate " + shellQuoted(test::sourcePath(file)) +
                                  " --rules row --json " + cert);
    std::remove(cert.c_str());
    return c;
  };
  // The marker in the corner: no cell has x < 0, every "-x,y" is a negation.
  const auto corner = v1Check("shapes/paper/square-05.shape");
  CHECK(corner.exitCode == 0);
  CHECK(nlohmann::json::parse(corner.out)["version"] == 1);
  // The default design holds both (-2, 2) and (2, 2): "-2,2" is refused, naming version 1.
  const auto tee = v1Check("shapes/default.shape");
  CHECK(tee.exitCode == 2);
  CHECK(tee.err.find(":8:11: version 1 wrote '-2,2' both for the cell -2,2 and for not 2,2") !=
        std::string::npos);
}

namespace {

// The first clause of `inv` that a step from a state satisfying every clause can falsify, one
// SAT call per clause: the question checkInvariant answers in chunks.
std::optional<std::size_t> firstFailingClause(const Circuit& circuit, const Invariant& inv) {
  CaDiCaL::Solver solver;
  Cnf cnf(solver);
  const StepEncoding e = encodeStep(cnf, circuit, inv);
  for (const auto& c : inv.clauses) {
    for (Term t : c) solver.add(termLit(inv, e.cur, e.curDefs, t));
    solver.add(0);
  }
  for (std::size_t j = 0; j < inv.clauses.size(); ++j) {
    for (Term t : inv.clauses[j]) solver.assume(-termLit(inv, e.nxt, e.nxtDefs, t));
    if (solver.solve() == 10) return j;
  }
  return std::nullopt;
}

}  // namespace

TEST_CASE("check-certificate names the first clause a step falsifies, as one call per clause "
          "would") {
  // The checker asks whole chunks of clauses at once and halves a failing chunk; on invariants
  // that fail at various positions (one clause dropped, a literal of one or of many removed) the
  // clause it reports is the first that one SAT call per clause finds, and the step it shows
  // from a state satisfying every clause falsifies that clause.
  const geometry::ShapeMap design =
      geometry::readShapeFile(test::sourcePath("shapes/real-size/u-20x20.shape"));
  const Circuit circuit = buildCircuit(design, "row");
  Deadline d(120);
  const InductionResult proof = proveByInduction(circuit, design, d);
  REQUIRE(proof.status == InductionResult::Status::Proved);
  const Invariant& inv = proof.invariant;
  REQUIRE(inv.clauses.size() > 300);
  std::size_t stepFailures = 0;
  std::set<std::size_t> positions;
  for (std::size_t k = 0; k < inv.clauses.size() && stepFailures < 18;
       k += 1 + inv.clauses.size() / 40) {
    for (const int how : {0, 1, 2}) {
      // 0: clause k dropped; 1: its last literal removed; 2: the last literal of every second
      // clause from k on removed, to have several clauses fail at once.
      Invariant weak = inv;
      const bool drop = how == 0;
      if (how == 0) {
        weak.clauses.erase(weak.clauses.begin() + static_cast<std::ptrdiff_t>(k));
      } else if (how == 1) {
        if (weak.clauses[k].size() < 2) continue;
        weak.clauses[k].pop_back();
      } else {
        // Only where the marker alone still satisfies the shorter clause, so that the check
        // gets past the initial state.
        const std::vector<bool> init = initialState(circuit, weak);
        const std::vector<bool> initDefs = evaluateDefinitions(weak, init);
        for (std::size_t j = k; j < weak.clauses.size(); j += 2) {
          if (weak.clauses[j].size() < 2) continue;
          const Term last = weak.clauses[j].back();
          weak.clauses[j].pop_back();
          if (!clauseValue(weak, init, initDefs, weak.clauses[j])) weak.clauses[j].push_back(last);
        }
      }
      Deadline dc(120);
      const CertificateCheck c = checkInvariant(circuit, design, weak, dc);
      const std::optional<std::size_t> first = firstFailingClause(circuit, weak);
      INFO("clause " << k << (drop ? " dropped" : " shortened") << " (" << how << "): " << c.failed);
      if (c.failed == "initial") continue;  // checked before any step
      if (c.failed != "step") {
        // Not a step failure: every clause is preserved (the certificate holds or admits a bad
        // state).
        CHECK(!first);
        continue;
      }
      REQUIRE(first);
      CHECK(*c.clause == *first);
      positions.insert(*first);
      ++stepFailures;
      // The step shown: from the structure, attaching the site, falsifies the clause.
      REQUIRE(c.site);
      std::vector<bool> after(weak.vars(), false);
      for (const geometry::Cell cell : c.state) after[static_cast<std::size_t>(design.indexOf(cell))] = true;
      after[static_cast<std::size_t>(design.indexOf(*c.site))] = true;
      const std::vector<bool> defs = evaluateDefinitions(weak, after);
      CHECK(!clauseValue(weak, after, defs, weak.clauses[*c.clause]));
    }
  }
  // Failures at several positions, so that the chunks' halving was exercised beyond the first.
  CHECK(stepFailures >= 4u);
  CHECK(positions.size() >= 3u);
}

TEST_CASE("check-certificate halves a chunk in which several clauses fail down to the first") {
  // Every clause of a stretch of the U's proof loses its last literal (where the marker alone
  // still satisfies it): many clauses of one chunk fail, on different steps, and the first
  // model the checker gets names one of them, not always the first. The clause reported is the
  // first that one SAT call per clause finds, and at least one of the stretches needed the
  // halving to get there.
  const geometry::ShapeMap design =
      geometry::readShapeFile(test::sourcePath("shapes/real-size/u-20x20.shape"));
  const Circuit circuit = buildCircuit(design, "row");
  Deadline d(120);
  const InductionResult proof = proveByInduction(circuit, design, d);
  REQUIRE(proof.status == InductionResult::Status::Proved);
  const Invariant& inv = proof.invariant;
  std::size_t halved = 0, cases = 0;
  for (std::size_t k = 0; k + 64 < inv.clauses.size(); k += inv.clauses.size() / 6) {
    Invariant weak = inv;
    const std::vector<bool> init = initialState(circuit, weak);
    const std::vector<bool> initDefs = evaluateDefinitions(weak, init);
    for (std::size_t j = k; j < k + 64; ++j) {
      if (weak.clauses[j].size() < 2) continue;
      const Term last = weak.clauses[j].back();
      weak.clauses[j].pop_back();
      if (!clauseValue(weak, init, initDefs, weak.clauses[j])) weak.clauses[j].push_back(last);
    }
    Deadline dc(120);
    const CertificateCheck c = checkInvariant(circuit, design, weak, dc);
    const std::optional<std::size_t> first = firstFailingClause(circuit, weak);
    INFO("stretch from clause " << k << ": " << c.failed << ", " << c.halvings << " halvings");
    REQUIRE(first);
    REQUIRE(c.failed == "step");
    CHECK(*c.clause == *first);
    ++cases;
    halved += c.halvings > 0;
  }
  CHECK(cases >= 5u);
  CHECK(halved >= 1u);

  // The halving itself, where the solver above may always have named the first failing clause
  // at once: an oracle that names the last failing clause of every range it is asked (the worst
  // a model can do), for every set of one to three failing clauses among the first 24 and every
  // start at or before the first of them. The halving must end at the first, in at most
  // log2 of the range plus one calls, and stop when a call stops.
  struct Answer {
    int res = 0;
    std::size_t first = 0;
  };
  std::size_t sets = 0, wrong = 0, slow = 0;
  std::string firstWrong;
  for (std::size_t a = 0; a < 24; ++a)
    for (std::size_t b = a; b < 24; ++b)
      for (std::size_t c = b; c < 24; ++c) {
        const std::set<std::size_t> failing{a, b, c};
        const auto failsIn = [&](std::size_t lo, std::size_t hi) {
          Answer x{20, 0};
          for (const std::size_t j : failing)
            if (j >= lo && j < hi) x = {10, j};
          return x;
        };
        for (std::size_t lo = 0; lo <= a; ++lo) {
          Answer found = failsIn(lo, 32);
          std::size_t calls = 0;
          ++sets;
          if (!narrowToFirstFailing(lo, found, failsIn, calls) || found.first != a) {
            if (wrong++ == 0)
              firstWrong = "failing {" + std::to_string(a) + ", " + std::to_string(b) + ", " +
                           std::to_string(c) + "} from " + std::to_string(lo) + ": ended at " +
                           std::to_string(found.first);
          }
          if (calls > 6) ++slow;
        }
      }
  INFO(firstWrong);
  CHECK(sets > 10000u);
  CHECK(wrong == 0u);
  CHECK(slow == 0u);
  Answer found{10, 9};
  std::size_t calls = 0;
  CHECK_FALSE(narrowToFirstFailing(std::size_t{0}, found,
                                   [](std::size_t, std::size_t) { return Answer{0, 0}; }, calls));
  CHECK(calls == 1u);
}

TEST_CASE("both checkers refuse a clause that only one far attachment falsifies, however deep "
          "its definitions") {
  // A proved invariant plus one clause "the cell farthest from the marker is empty": the marker
  // alone satisfies it, every earlier clause stays preserved (the hypothesis only grew), and the
  // one step that falsifies it attaches that far site. The same clause is then asked again
  // through a chain of definitions hundreds deep that alternates or, and and negation, so that
  // a checker must follow a change through every level of the chain (the site-by-site checker's
  // "touched" clauses and definitions) and encode each level in the polarity its use needs.
  // Both checkers, the monolithic one and the site-by-site one, must name that clause and site;
  // under `row` and under alg1 (whose attachments read the whole perimeter walk).
  struct Case {
    const char* shape;
    const char* rules;
  };
  for (const Case k : {Case{"shapes/real-size/u-20x20.shape", "row"},
                       Case{"shapes/paper/square-06.shape", "alg1:1C"}}) {
    const geometry::ShapeMap design = geometry::readShapeFile(test::sourcePath(k.shape));
    const Circuit circuit = buildCircuit(design, k.rules);
    Deadline d(120);
    const InductionResult proof = proveByInduction(circuit, design, d);
    INFO(k.shape << " under " << k.rules << ": " << proof.reason);
    REQUIRE(proof.status == InductionResult::Status::Proved);
    std::size_t far = 0;
    for (std::size_t i = 0; i < design.size(); ++i) {
      const geometry::Cell c = design.cells()[i], f = design.cells()[far];
      if (std::abs(c.x) + std::abs(c.y) > std::abs(f.x) + std::abs(f.y)) far = i;
    }
    const geometry::Cell farCell = design.cells()[far];
    for (const std::size_t depth : {std::size_t{0}, std::size_t{301}}) {
      Invariant tampered = proof.invariant;
      Term t = tampered.cell(far);
      for (std::size_t level = 0; level < depth; ++level) {
        // or(t), and(t) and or(!t): the value of the far cell, or its negation, at every level.
        const bool negate = level % 3 == 2;
        t = tampered.define(level % 3 == 1, {Term{t.ref, t.negated != negate}});
        if (negate) t.negated = true;
      }
      tampered.clauses.push_back({Term{t.ref, !t.negated}});
      const std::size_t added = tampered.clauses.size() - 1;
      for (const bool split : {false, true}) {
        INFO("depth " << depth << (split ? ", site by site" : ", monolithic"));
        Deadline dc(120);
        const CertificateCheck c = split
                                       ? checkInvariantSiteBySite(circuit, design, tampered, dc)
                                       : checkInvariant(circuit, design, tampered, dc);
        REQUIRE(c.failed == "step");
        CHECK(*c.clause == added);
        REQUIRE(c.site);
        CHECK(*c.site == farCell);
      }
    }
  }
}

TEST_CASE("the checker's and induction's final questions stop at the deadline while they encode") {
  // On the 100 x 100 square each question's encoding (the step or a bad state's cone, and the
  // invariant's definitions) takes seconds: with the deadline already passed, they end at once
  // (the checker throws, as check-certificate expects; badStateAllowed answers nullopt) instead
  // of building everything and only then finding the solver stopped.
  std::string text;
  for (int y = 0; y < 100; ++y) text += std::string(100, '#') + "\n";
  text[50 * 101 + 50] = 'M';
  const geometry::ShapeMap design = geometry::parseShape(text, "square-100");
  const Circuit circuit = buildCircuit(design, "row");
  const Invariant inv = candidateInvariant(design);
  REQUIRE(inv.clauses.size() > 10000u);
  using Clock = std::chrono::steady_clock;
  const auto secondsSince = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  {
    Deadline passed(1e-9);
    const auto start = Clock::now();
    CHECK_FALSE(badStateAllowed(circuit, design, inv, passed).has_value());
    CHECK(secondsSince(start) < 0.25);
  }
  {
    Deadline passed(1e-9);
    const auto start = Clock::now();
    CHECK_THROWS_AS(checkInvariant(circuit, design, inv, passed), std::runtime_error);
    CHECK(secondsSince(start) < 0.25);
  }
}

TEST_CASE(
    "the checker's coarse alg1 circuit takes every step of the default one, and its answers "
    "are the default circuit's") {
  // The checker asks consecution of a coarse circuit first (buildCircuit's `coarse`: alg1 cuts
  // its look back at the flag sooner). That is sound only if every site the default circuit
  // attaches, the coarse one attaches too, in every state: on random structures of designs with
  // walls, corners and holes, for each variant.
  std::mt19937_64 rng(31);
  for (const char* shape :
       {"shapes/paper/square-06.shape", "shapes/paper/fig5.shape", "shapes/real-size/u-20x20.shape",
        "shapes/real-size/square-16-two-holes.shape"}) {
    const geometry::ShapeMap design = geometry::readShapeFile(test::sourcePath(shape));
    for (const char* rules : {"alg1:1A", "alg1:1B", "alg1:1C"}) {
      if (std::string(rules) == "alg1:1A" && !circuitObstacle(design, rules).empty()) continue;
      if (std::string(rules) == "alg1:1A" && !design.markerEdge()) continue;
      INFO(shape << " under " << rules);
      const Circuit fine = buildCircuit(design, rules);
      const Circuit coarse = buildCircuit(design, rules, nullptr, true);
      REQUIRE(coarse.coarser);
      REQUIRE(!fine.coarser);
      std::size_t onlyCoarse = 0;
      for (int round = 0; round < 400; ++round) {
        // Structures of every density, the marker always held.
        const double density = (round % 10) / 10.0;
        std::vector<bool> p(design.size());
        for (std::size_t i = 0; i < p.size(); ++i)
          p[i] = fine.block[i] == kTrue || std::uniform_real_distribution<>(0, 1)(rng) < density;
        const std::vector<bool> inputs(fine.aig.inputCount(), false);
        const std::vector<bool> vf = fine.aig.evaluate(inputs, fine.latchValues(p, {}));
        const std::vector<bool> vc = coarse.aig.evaluate(inputs, coarse.latchValues(p, {}));
        for (std::size_t i = 0; i < design.size(); ++i) {
          const bool f = Aig::valueOf(vf, fine.attachable[i]),
                     c = Aig::valueOf(vc, coarse.attachable[i]);
          CHECK((!f || c));
          onlyCoarse += c && !f;
        }
      }
      INFO("sites only the coarse circuit attaches: " << onlyCoarse);
      SUCCEED();
    }
  }
}

TEST_CASE(
    "with a coarse circuit the checker still accepts what the default one proves and "
    "names the same failing clause") {
  // Where the coarse circuit's steps break a clause that the default circuit's preserve, the
  // checker must ask the default circuit again and answer as it does. Stood in for here by
  // `adjacent` as the coarse circuit of `row` (every row site is an adjacent one, and a `row`
  // invariant is not preserved by adjacent's steps): a valid certificate still holds, and a
  // tampered one fails at the clause and site the checker names without it.
  const geometry::ShapeMap design =
      geometry::readShapeFile(test::sourcePath("shapes/real-size/u-20x20.shape"));
  const Circuit circuit = buildCircuit(design, "row");
  const Circuit coarse = buildCircuit(design, "adjacent");
  Deadline d(120);
  const InductionResult proof = proveByInduction(circuit, design, d);
  REQUIRE(proof.status == InductionResult::Status::Proved);
  {
    Deadline dc(120);
    const CertificateCheck onlyCoarse = checkInvariant(coarse, design, proof.invariant, dc);
    REQUIRE(onlyCoarse.failed == "step");  // what makes this a test of the second question
    Deadline dd(120);
    CHECK(checkInvariant(circuit, design, proof.invariant, dd, &coarse).holds);
  }
  for (std::size_t k = 0; k < proof.invariant.clauses.size(); k += 97) {
    Invariant weak = proof.invariant;
    weak.clauses.erase(weak.clauses.begin() + static_cast<std::ptrdiff_t>(k));
    Deadline d1(120), d2(120);
    const CertificateCheck plain = checkInvariant(circuit, design, weak, d1);
    const CertificateCheck both = checkInvariant(circuit, design, weak, d2, &coarse);
    INFO("clause " << k << " dropped: " << plain.failed);
    CHECK(both.holds == plain.holds);
    CHECK(both.failed == plain.failed);
    CHECK(both.clause == plain.clause);
    CHECK(both.site == plain.site);
  }
}

TEST_CASE(
    "the site-by-site checker answers on two threads, with the bad states asked beside the step "
    "question, as on one") {
  // With more than one thread, checkInvariantSiteBySite asks blocked, trapped and dead end while
  // the other thread asks site codes, and stops them when a step fails. The answer must not
  // show it: a valid certificate holds; an invariant that every step preserves but that
  // admits a bad state (no clause at all) fails as "bad" with the same kind and state; and where
  // both a step and a bad state break it (the one clause "the farthest cell is empty"), the
  // failing step is the answer, as when the questions are asked in turn.
  for (const char* shape : {"shapes/paper/square-06.shape", "shapes/real-size/u-20x20.shape"}) {
    const geometry::ShapeMap design = geometry::readShapeFile(test::sourcePath(shape));
    const Circuit circuit = buildCircuit(design, "alg2-fixed");
    Deadline d(120);
    const InductionResult proof = proveFaceRelation(circuit, design, d);
    INFO(shape << ": " << proof.reason);
    REQUIRE(proof.status == InductionResult::Status::Proved);
    std::size_t far = 0;
    for (std::size_t i = 0; i < design.size(); ++i) {
      const geometry::Cell c = design.cells()[i], f = design.cells()[far];
      if (std::abs(c.x) + std::abs(c.y) > std::abs(f.x) + std::abs(f.y)) far = i;
    }
    Invariant none;
    none.cells = proof.invariant.cells;
    Invariant farEmpty = none;
    farEmpty.clauses.push_back({farEmpty.cell(far, true)});
    Invariant tampered = proof.invariant;
    tampered.clauses.push_back({tampered.cell(far, true)});
    struct Expected {
      const Invariant* inv;
      const char* failed;
    };
    for (const Expected e : {Expected{&proof.invariant, ""}, Expected{&none, "bad"},
                             Expected{&farEmpty, "step"}, Expected{&tampered, "step"}}) {
      Deadline d1(120), d2(120);
      const CertificateCheck one = checkInvariantSiteBySite(circuit, design, *e.inv, d1, 1);
      const CertificateCheck two = checkInvariantSiteBySite(circuit, design, *e.inv, d2, 2);
      INFO(e.inv->clauses.size() << " clauses, expected '" << e.failed << "'; one thread '"
                                 << one.failed << "', two '" << two.failed << "'");
      CHECK(one.holds == (std::string(e.failed).empty()));
      CHECK(one.failed == e.failed);
      CHECK(two.holds == one.holds);
      CHECK(two.failed == one.failed);
      CHECK(two.badKind == one.badKind);
      CHECK(two.clause == one.clause);
      CHECK(two.site == one.site);
      CHECK(two.state == one.state);
      if (std::string(e.failed) == "bad") CHECK(!one.badKind.empty());
      if (std::string(e.failed) == "step") {
        REQUIRE(one.site);
        CHECK(*one.site == design.cells()[far]);
      }
    }
  }
}
