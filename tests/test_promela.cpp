// The SPIN cross-check: the Promela export of verifier/PromelaExport.h is an
// encoding of SPEC §3 independent of the explorer, so SPIN and `cairn verify` agreeing on state
// counts and verdicts tests both.
//
// The relation checked, and why (PromelaExport.cpp has the full argument):
// - SPIN "states, stored" == cairn `states` + kPromelaStateOffset, and the offset is 0: SPIN
//   stores a state only at the model's loop head, whose state vector is the cell bits alone; the
//   marker bit is set by its initialiser (no state before the marker), a state without an
//   attachable site loops back to itself (no end state), and checks plus attachment form one
//   atomic sequence (no intermediate states).
// - SPIN "transitions" == 1 (its initial state) + cairn `transitions` + the states without an
//   attachable site (each has one `else` self-loop): the dead ends, plus P = S itself, which
//   every design below reaches under every rule set.
// - `pan -c0` counts every error and goes on; each state is checked once per property, so
//   errors == dead_end + blocked + trapped of `cairn verify --explore-all`, and errors > 0 iff
//   cairn's verdict is "counterexample".
//
// Each case runs spin -a, cc and pan in its own temporary directory. pan.c is compiled at -O0:
// the models are tiny, so compiling dominates, and the optimisation level cannot change what an
// exhaustive search stores (the benchmark, bench/verify_vs_spin.sh, uses -O2).

#include <stdlib.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <stdexcept>
#include <string>

#include "geometry/ShapeParser.h"
#include "tests/CliRunner.h"
#include "verifier/PromelaExport.h"

namespace {

using cairn::test::runCairn;
using cairn::test::slurp;

// A scratch directory removed when the test case ends.
class TempDir {
 public:
  TempDir() {
    char pattern[] = "/tmp/cairn_promela_XXXXXX";
    if (!::mkdtemp(pattern)) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

long long captureCount(const std::string& log, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex(pattern)))
    throw std::runtime_error("pan output lacks /" + pattern + "/:\n" + log);
  return std::stoll(m[1].str());
}

struct SpinResult {
  long long stored = 0;
  long long transitions = 0;
  long long errors = 0;
  std::string log;
};

// spin -a, cc, pan -c0 on `model` inside `dir`; throws with the logs when a step fails.
SpinResult runSpin(const TempDir& dir, const std::string& model) {
  writeFile(dir.file("model.pml"), model);
  const std::string cd = "cd '" + dir.path() + "' && ";
  auto step = [&](const std::string& what, const std::string& cmd) {
    const int status = std::system((cd + cmd + " >" + what + ".log 2>&1").c_str());
    if (status != 0) throw std::runtime_error(what + " failed:\n" + slurp(dir.file(what + ".log")));
  };
  step("spin", "spin -a model.pml");
  step("cc", "cc -O0 -DNOREDUCE -DSAFETY -o pan pan.c");
  // -c0: count all errors, never stop; -m: depth bound far above 3 steps per attached block;
  // -w16: a small hash table (collisions are chained, the search stays exhaustive).
  step("pan", "./pan -c0 -m100000 -w16");
  SpinResult r;
  r.log = slurp(dir.file("pan.log"));
  REQUIRE(r.log.find("Full statespace search") != std::string::npos);
  REQUIRE(r.log.find("max search depth too small") == std::string::npos);
  r.stored = captureCount(r.log, R"((\d+) states, stored)");
  r.transitions = captureCount(r.log, R"((\d+) transitions \(= stored\+matched\))");
  r.errors = captureCount(r.log, R"(errors: (\d+))");
  return r;
}

struct Case {
  const char* name;
  const char* shape;  // .shape text, the top line northmost
  // Hand-counted states and transitions under adjacent, physical and row (-1: not hand-counted);
  // the derivations are next to the table below.
  long long handStates[3];
  long long handTransitions[3];
  // Whether cairn and SPIN must find a counterexample, per rule set (SPEC §3).
  bool counterexample[3];
};

const char* const kRules[3] = {"adjacent", "physical", "row"};

// Hand counts. 2x2, marker at the south-west corner: P is a connected set holding M, so
// {M}, +E, +N, +E+N, +E+NE, +N+NE, all four = 7 states; successors 2+2+2+1+1+1+0 = 9. No site of
// a 2x2 square has two opposite design neighbours, and every row/column agreement holds (rows
// and columns have two cells), so all three rule sets give 7 and 9.
// L-tromino, marker at the corner: {M}, +E, +N, all = 4 states, 2+1+1 = 4 transitions.
// 1x4 bar, marker second from the west: P is an interval [a, b] holding the marker, a in 2
// ways, b in 3: 6 states; successors (a can grow) + (b can grow) sum to 7. Nothing can be
// blocked and a bar's columns have one cell, so all rules agree. Marker at the west end: the 4
// prefixes, 3 transitions.
// T (a 5-cell bar north of the marker, one stem cell south): stem in or out (2) times the top
// part (empty, or one of 3 x 3 intervals holding the cell above the marker): 20 states;
// transitions: per stem value 1 + 12 along the top, 26, plus 10 for the stem = 36. The top
// bar fills as an interval, so nothing is blocked, and every agreement holds.
const Case kCases[] = {
    {"2x2, marker at a corner", "##\nM#\n", {7, 7, 7}, {9, 9, 9}, {false, false, false}},
    {"L-tromino", "#\nM#\n", {4, 4, 4}, {4, 4, 4}, {false, false, false}},
    {"1x4 bar, marker second", "#M##\n", {6, 6, 6}, {7, 7, 7}, {false, false, false}},
    {"1x4 bar, marker at the end", "M###\n", {4, 4, 4}, {3, 3, 3}, {false, false, false}},
    {"T", "#####\n..M..\n..#..\n", {20, 20, 20}, {36, 36, 36}, {false, false, false}},
    // adjacent and physical fail on the 3x3 square, row does not.
    {"3x3, marker at a corner", "###\n###\nM##\n", {-1, -1, -1}, {-1, -1, -1}, {true, true, false}},
    // A deliberate gap in the top row splits it into two rows of two cells each.
    {"gap in the top row",
     "##.##\n#####\n##M##\n",
     {-1, -1, -1},
     {-1, -1, -1},
     {true, true, false}},
    // Two holes (not a valid design; verify takes it): even row reaches a trapped site.
    {"holes", "###.\n#.#.\n##.M\n####\n", {-1, -1, -1}, {-1, -1, -1}, {true, true, true}},
};

void crossCheck(const Case& c, int rule) {
  CAPTURE(c.name, kRules[rule]);
  TempDir dir;
  const std::string shapePath = dir.file("design.shape");
  writeFile(shapePath, c.shape);
  const auto design = cairn::geometry::parseShape(c.shape, c.name);
  const SpinResult spin = runSpin(dir, cairn::verifier::exportPromela(design, kRules[rule]));
  CAPTURE(spin.log);

  if (c.handStates[rule] >= 0) {
    CHECK(spin.stored == c.handStates[rule] + cairn::verifier::kPromelaStateOffset);
    // The only state without an attachable site is P = S.
    CHECK(spin.transitions == 1 + c.handTransitions[rule] + 1);
  }
  CHECK((spin.errors > 0) == c.counterexample[rule]);

  const auto verify =
      runCairn("verify '" + shapePath + "' --rules " + kRules[rule] + " --json --explore-all");
  CAPTURE(verify.out, verify.err);
  REQUIRE(verify.exitCode == (c.counterexample[rule] ? 1 : 0));
  const auto doc = nlohmann::json::parse(verify.out);
  const long long states = doc.at("states");
  const long long transitions = doc.at("transitions");
  const auto& v = doc.at("violations");
  const long long deadEnds = v.at("dead_end");
  const long long violations =
      deadEnds + v.at("blocked").get<long long>() + v.at("trapped").get<long long>();
  CHECK(doc.at("verdict") == (c.counterexample[rule] ? "counterexample" : "correct"));
  CHECK(spin.stored == states + cairn::verifier::kPromelaStateOffset);
  CHECK(spin.transitions == 1 + transitions + deadEnds + 1);
  CHECK(spin.errors == violations);
  if (c.handStates[rule] >= 0) {
    CHECK(states == c.handStates[rule]);
    CHECK(transitions == c.handTransitions[rule]);
  }
}

}  // namespace

TEST_CASE("SPIN agrees with cairn under adjacent", "[promela][spin]") {
  for (const Case& c : kCases) crossCheck(c, 0);
}

TEST_CASE("SPIN agrees with cairn under physical", "[promela][spin]") {
  for (const Case& c : kCases) crossCheck(c, 1);
}

TEST_CASE("SPIN agrees with cairn under row", "[promela][spin]") {
  for (const Case& c : kCases) crossCheck(c, 2);
}

TEST_CASE("the model has one bit and one guard per cell, the marker's bit set", "[promela]") {
  const auto design = cairn::geometry::parseShape("##\nM#\n", "square");
  const std::string model = cairn::verifier::exportPromela(design, "row");
  // Row-major from the south: the marker (0, 0) is cell 0, (0, 1) is cell 2.
  CHECK(model.find("bit c0 = 1;  /* (0, 0), the marker */") != std::string::npos);
  CHECK(model.find("bit c2;  /* (0, 1) */") != std::string::npos);
  CHECK(model.find("bit c4") == std::string::npos);
  for (int i = 0; i < 4; ++i)
    CHECK(model.find(":: attachable" + std::to_string(i) + " -> c" + std::to_string(i) + " = 1") !=
          std::string::npos);
  CHECK(model.find(":: attachable4") == std::string::npos);
  // No site of a 2x2 square has two opposite design neighbours.
  CHECK(model.find("#define blocked 0\n") != std::string::npos);
}

TEST_CASE("exportPromela refuses unknown rule sets and unpackable designs", "[promela]") {
  const auto square = cairn::geometry::parseShape("##\nM#\n", "square");
  CHECK_THROWS_WITH(cairn::verifier::exportPromela(square, "alg2"),
                    "export-promela: unknown rule set 'alg2'; the Promela export knows "
                    "adjacent, physical, row");
  // 29 x 29: neither side fits an int mask with its padding.
  std::string big;
  for (int y = 0; y < 29; ++y) big += std::string(y == 0 ? "M" : "#") + std::string(28, '#') + "\n";
  CHECK_THROWS_WITH(cairn::verifier::exportPromela(cairn::geometry::parseShape(big, "big"), "row"),
                    "export-promela: the design's bounding box is 29 x 29; the Promela trapped "
                    "check needs one side of at most 28 cells");
  // A 1 x 40 bar is packed by columns instead.
  const auto bar = cairn::geometry::parseShape("M" + std::string(39, '#') + "\n", "bar");
  const std::string model = cairn::verifier::exportPromela(bar, "adjacent");
  CHECK(model.find("hidden int cairnFree[40];") != std::string::npos);
}

TEST_CASE("cairn export-promela writes stdout or a file, and reports bad input", "[promela][cli]") {
  TempDir dir;
  const std::string shape = dir.file("square.shape");
  writeFile(shape, "##\nM#\n");
  const auto design = cairn::geometry::parseShape("##\nM#\n", "square");

  const auto toStdout = runCairn("export-promela '" + shape + "' --rules physical");
  CHECK(toStdout.exitCode == 0);
  CHECK(toStdout.out == cairn::verifier::exportPromela(design, "physical"));

  const std::string out = dir.file("model.pml");
  const auto toFile = runCairn("export-promela '" + shape + "' --rules row -o '" + out + "'");
  CHECK(toFile.exitCode == 0);
  CHECK(toFile.out.empty());
  CHECK(slurp(out) == cairn::verifier::exportPromela(design, "row"));

  const auto json = runCairn("export-promela '" + shape + "' --rules row -o '" + out + "' --json");
  CHECK(json.exitCode == 0);
  const auto doc = nlohmann::json::parse(json.out);
  CHECK(doc.at("rules") == "row");
  CHECK(doc.at("cells") == 4);
  CHECK(doc.at("states_offset") == cairn::verifier::kPromelaStateOffset);
  CHECK(doc.at("output") == out);
  CHECK(doc.at("model").is_null());

  const auto unknown = runCairn("export-promela '" + shape + "' --rules alg1");
  CHECK(unknown.exitCode == 2);
  CHECK(unknown.out.empty());
  CHECK(unknown.err == "cairn: " + shape +
                           ": export-promela: unknown rule set 'alg1'; the Promela export knows "
                           "adjacent, physical, row\n");

  const auto missing = runCairn("export-promela '" + dir.file("absent.shape") + "' --rules row");
  CHECK(missing.exitCode == 2);
  CHECK(missing.err.find("absent.shape") != std::string::npos);

  const auto unwritable = runCairn("export-promela '" + shape + "' --rules row -o '" +
                                   dir.file("no/such/dir.pml") + "'");
  CHECK(unwritable.exitCode == 2);
  CHECK(unwritable.err == "cairn: --output: cannot write " + dir.file("no/such/dir.pml") +
                              ": the directory " + dir.file("no/such") + " does not exist\n");
}
