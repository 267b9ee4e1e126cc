// `cairn replay` and verifier::replay: every step checked under the rule set, the first refused
// one named with its reason, malformed traces rejected as input errors, counterexamples replayed.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "geometry/ShapeParser.h"
#include "tests/CliRunner.h"
#include "verifier/Explorer.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"

using cairn::geometry::Cell;
using cairn::test::runCairn;
using cairn::test::sourcePath;
using namespace cairn::verifier;

namespace {

// shapes/paper/square-03.shape: 3 x 3, marker in the top-left corner (x = 0..2, y = 0..-2).
std::string square3() { return "'" + sourcePath("shapes/paper/square-03.shape") + "'"; }

}  // namespace

TEST_CASE("parseTrace reads the forms cairn prints and names the first malformed element") {
  CHECK(parseTrace("1,0 0,-1  2,3") == std::vector<Cell>{{1, 0}, {0, -1}, {2, 3}});
  CHECK(parseTrace("(1, 0) (0, -1)") == std::vector<Cell>{{1, 0}, {0, -1}});
  CHECK(parseTrace("[[1, 0], [0, -1]]") == std::vector<Cell>{{1, 0}, {0, -1}});
  CHECK(parseTrace("").empty());
  CHECK_THROWS_WITH(parseTrace("1,0 x,2"),
                    "trace element 2: expected x,y (two integers) at character 5 of \"1,0 x,2\"");
  CHECK_THROWS_WITH(parseTrace("1,0 2"),
                    "trace element 2: expected x,y (two integers) at character 6 of \"1,0 2\"");
  CHECK_THROWS_WITH(parseTrace("1,0;2,0"), "trace element 1: unexpected ';' at character 4");
  CHECK(parseCell(" 3, -4 ") == Cell{3, -4});
  CHECK_FALSE(parseCell("3"));
  CHECK_FALSE(parseCell("3,4,5"));
}

TEST_CASE("replay names the first step the rule set refuses, and why") {
  const auto design = cairn::geometry::readShapeFile(sourcePath("shapes/paper/square-03.shape"));
  // Top row full, then (2, -1) starts the middle row; (0, -1) would be a second, separated block
  // in that row.
  const std::vector<Cell> trace = {{1, 0}, {2, 0}, {2, -1}, {0, -1}, {1, -1}};
  const auto row = ruleSetNamed("row").make(design, "");
  const ReplayResult r = replay(design, *row, trace);
  REQUIRE(r.refused);
  CHECK(*r.refused == 3);
  CHECK(r.steps.size() == 4);
  CHECK(r.traceLength == 5);
  CHECK(r.steps[2].allowed);
  CHECK_FALSE(r.steps[3].allowed);
  CHECK(r.steps[3].reason ==
        "the block at (0, 0) (north of (0, -1)) disagrees: the row of (0, -1) already holds a "
        "block at (2, -1) and neither (-1, -1) nor (1, -1) holds one, so the new block would be "
        "separated from it (Fig. 2B)");
  CHECK(r.structure == std::vector<Cell>{{2, -1}, {0, 0}, {1, 0}, {2, 0}});
  CHECK(r.violations.empty());

  // Under physical the first four steps are allowed and leave (1, -1) blocked between (0, -1)
  // and (2, -1), the unfillable gap of Fig. 2B; step 5, filling it, is refused.
  const auto physical = ruleSetNamed("physical").make(design, "");
  const ReplayResult p = replay(design, *physical, trace);
  REQUIRE(p.refused);
  CHECK(*p.refused == 4);
  CHECK(p.steps[3].violations == std::vector<Property>{Property::Blocked});
  CHECK(p.steps[4].reason ==
        "(1, -1) is blocked: (0, -1) and (2, -1) hold blocks on opposite sides of it (Fig. 2A)");
  REQUIRE(p.violations.size() == 1);
  CHECK(p.violations[0].kind == Property::Blocked);
  CHECK(p.violations[0].cells == std::vector<Cell>{{1, -1}, {0, -1}, {2, -1}});
}

TEST_CASE("a counterexample from verify replays to its violation") {
  const auto design = cairn::geometry::readShapeFile(sourcePath("shapes/paper/square-03.shape"));
  const auto rules = ruleSetNamed("physical").make(design, "");
  const Verification v = explore(design, *rules, "physical", SearchOptions{});
  REQUIRE(v.counterexample);
  const ReplayResult r = replay(design, *rules, v.counterexample->trace);
  CHECK_FALSE(r.refused);
  CHECK(r.steps.size() == v.counterexample->trace.size());
  REQUIRE_FALSE(r.violations.empty());
  CHECK(r.violations[0].kind == v.counterexample->kind);
  CHECK(r.violations[0].cells == v.counterexample->cells());
  CHECK(r.structure == v.counterexample->structure);
}

TEST_CASE("cairn replay: exit 1 on a refused step or a violation, 0 on a clean trace") {
  auto r = runCairn("replay " + square3() + " --rules row --trace '1,0 2,0 2,-1 0,-1'");
  CHECK(r.exitCode == 1);
  CHECK(r.out.find("step 4: (0, -1) NOT ALLOWED under row: the block at (0, 0) (north of (0, -1)) "
                   "disagrees") != std::string::npos);
  CHECK(r.out.find("step 4 is not allowed") != std::string::npos);

  // The trace may also come as separate arguments.
  r = runCairn("replay " + square3() + " --rules row --trace 1,0 2,0 2,-1 0,-1");
  CHECK(r.exitCode == 1);
  CHECK(r.out.find("replay of 4 steps") != std::string::npos);
  CHECK(r.out.find("step 4 is not allowed") != std::string::npos);

  r = runCairn("replay " + square3() + " --rules physical --trace '1,0 2,0 2,-1 0,-1' --json");
  CHECK(r.exitCode == 1);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["refused"].is_null());
  CHECK(j["steps"].size() == 4);
  CHECK(j["steps"][3]["violations"] == nlohmann::json::array({"blocked"}));
  CHECK(j["violations"][0]["kind"] == "blocked");
  CHECK(j["violations"][0]["cells"] == nlohmann::json::parse("[[1, -1], [0, -1], [2, -1]]"));

  r = runCairn("replay " + square3() + " --rules row --trace '1,0 2,0 0,-1 1,-1 2,-1' --json");
  CHECK(r.exitCode == 0);
  j = nlohmann::json::parse(r.out);
  CHECK(j["refused"].is_null());
  CHECK(j["violations"].empty());
  CHECK(j["complete"] == false);
  CHECK(j["structure"].size() == 6);
}

TEST_CASE("cairn replay: malformed traces and impossible cells are input errors") {
  auto r = runCairn("replay " + square3() + " --rules row --trace '1,0 x'");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--trace: trace element 2: expected x,y") != std::string::npos);
  r = runCairn("replay " + square3() + " --rules row --trace '5,5'");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--trace: trace step 1: (5, 5) is not a cell of the design") !=
        std::string::npos);
  r = runCairn("replay " + square3() + " --rules row --trace '1,0 1,0'");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("trace step 2: (1, 0) appears already at step 1") != std::string::npos);
  r = runCairn("replay " + square3() + " --rules row --trace '0,0'");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("trace step 1: (0, 0) is the marker") != std::string::npos);
  r = runCairn("replay " + square3() + " --rules nope --trace '1,0'");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("unknown rule set 'nope'") != std::string::npos);
}

TEST_CASE("cairn replay --marker moves the marker as verify --all-markers reports it") {
  // With the marker at the centre (1, -1) of the file's frame, (1, 0) of the trace is the
  // file's (2, -1).
  auto r = runCairn("replay " + square3() +
                    " --rules physical --marker 1,-1 --trace "
                    "'1,0 1,1 -1,0 -1,1' --json");
  CHECK(r.exitCode == 1);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["refused"].is_null());
  CHECK(j["violations"][0]["kind"] == "blocked");
  CHECK(j["violations"][0]["cells"] == nlohmann::json::parse("[[0, 1], [-1, 1], [1, 1]]"));
  r = runCairn("replay " + square3() + " --rules row --marker 7,7 --trace '1,0'");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--marker (7, 7) is not a cell of the design") != std::string::npos);
}
