// Construction orders, the partial order and `cairn plan`: exact round
// counts on hand-checked designs, the every-order property of rounds (checked by an independent
// permutation replay), the partial order of small designs against hand-computed relations, the
// Boost transitive reduction, the DOT text, the JSON fields and the exit codes.

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "geometry/ShapeParser.h"
#include "planner/BuildPlan.h"
#include "planner/ConstructionOrder.h"
#include "planner/PartialOrder.h"
#include "reports/PlanReport.h"
#include "tests/CliRunner.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"

using cairn::geometry::Cell;
using cairn::geometry::ShapeMap;
using namespace cairn::planner;
using cairn::test::runCairn;
using cairn::test::sourcePath;
using Edges = std::vector<std::pair<std::size_t, std::size_t>>;

namespace {

ShapeMap shape(const std::string& grid) { return cairn::geometry::parseShape(grid, "t.shape"); }

std::unique_ptr<cairn::verifier::RuleSet> rules(const std::string& name, const ShapeMap& s) {
  return cairn::verifier::ruleSetNamed(name).make(s, "");
}

Schedule schedule(const std::string& grid, const std::string& ruleName, unsigned robots) {
  const ShapeMap s = shape(grid);
  ScheduleOptions o;
  o.robots = robots;
  const auto r = rules(ruleName, s);
  Schedule result = scheduleRounds(s, *r, ruleName, o);
  // Whatever the search did, the schedule it returns must pass the independent check.
  if (result.complete) CHECK(checkSchedule(s, *r, robots, result.rounds) == "");
  return result;
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/cairn_test_plan_" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("a 1x5 bar: the marker at its end allows one site at a time, at its centre two") {
  for (unsigned k : {1u, 2u, 3u}) {
    const Schedule end = schedule("M####\n", "row", k);
    CHECK(end.complete);
    CHECK(end.rounds.size() == 4);
    CHECK(end.optimal);
    CHECK(end.lowerBound == (4 + k - 1) / k);
  }
  // K = 2 at the end: the lower bound is 2, so only the exact search proves 4.
  const Schedule end2 = schedule("M####\n", "row", 2);
  CHECK(end2.method == ScheduleMethod::Exact);
  CHECK(end2.rounds == std::vector<std::vector<Cell>>{{{1, 0}}, {{2, 0}}, {{3, 0}}, {{4, 0}}});

  const Schedule centre1 = schedule("##M##\n", "row", 1);
  CHECK(centre1.rounds.size() == 4);
  const Schedule centre2 = schedule("##M##\n", "row", 2);
  CHECK(centre2.rounds ==
        std::vector<std::vector<Cell>>{{{-1, 0}, {1, 0}}, {{-2, 0}, {2, 0}}});
  CHECK(centre2.optimal);
  CHECK(centre2.method == ScheduleMethod::Greedy);  // it meets the lower bound 2
  const Schedule centre3 = schedule("##M##\n", "row", 3);
  CHECK(centre3.rounds.size() == 2);
}

TEST_CASE("a 2x3 rectangle under row: 3 rounds for K = 2 and for K = 3") {
  // M at (0, 0); (1, 0), (2, 0); (0, 1), (1, 1), (2, 1). From the marker only (1, 0) and (0, 1)
  // are attachable, and (2, 1) needs (2, 0) or (1, 1) first: 3 rounds however many robots.
  const Schedule k2 = schedule("###\nM##\n", "row", 2);
  CHECK(k2.rounds.size() == 3);
  CHECK(k2.optimal);
  CHECK(k2.rounds.front() == std::vector<Cell>{{1, 0}, {0, 1}});
  const Schedule k3 = schedule("###\nM##\n", "row", 3);
  CHECK(k3.rounds.size() == 3);
  CHECK(k3.lowerBound == 2);
  CHECK(k3.method == ScheduleMethod::Exact);
  CHECK(k3.optimal);
}

TEST_CASE("a round must stay attachable in every order") {
  const ShapeMap s = shape("###\nM##\n");
  const auto row = rules("row", s);
  // After (1, 0) and (2, 0), both (0, 1) and (2, 1) are attachable, but once (0, 1) holds a block
  // row y = 1 has one and (2, 1)'s neighbours (1, 1), (3, 1) hold none: row refuses (2, 1).
  CHECK(checkSchedule(s, *row, 2, {{{1, 0}}, {{2, 0}}, {{0, 1}, {2, 1}}, {{1, 1}}}) ==
        "round 3: (2, 1) is not attachable after (0, 0), (1, 0), (2, 0), (0, 1)");
  // The same sites one at a time are fine in the order (0, 1), (1, 1), (2, 1).
  CHECK(checkSchedule(s, *row, 1, {{{1, 0}}, {{2, 0}}, {{0, 1}}, {{1, 1}}, {{2, 1}}}) == "");
  CHECK(checkSchedule(s, *row, 1, {{{1, 0}, {0, 1}}}) == "round 1 has 2 sites, not 1 to 1");
  CHECK(checkSchedule(s, *row, 2, {{{1, 0}}}) == "the schedule does not complete the design");
  // physical: (1, 0) between the marker and (2, 0) is blocked, so no schedule may leave it.
  const auto physical = rules("physical", s);
  CHECK(checkSchedule(s, *physical, 1, {{{0, 1}}, {{1, 1}}, {{2, 1}}, {{2, 0}}, {{1, 0}}}) ==
        "round 4: attaching (2, 0) leaves a blocked or trapped site");
}

TEST_CASE("alg2 read literally dead-ends on the L-tromino: the plan names where") {
  const ShapeMap s = shape("##\nM.\n");
  const auto alg2 = rules("alg2", s);
  const Schedule r = scheduleRounds(s, *alg2, "alg2", {});
  CHECK_FALSE(r.complete);
  CHECK(r.provenImpossible);
  CHECK(r.method == ScheduleMethod::Exact);
  CHECK(r.stuckStructure == std::vector<Cell>{{0, 0}, {0, 1}});
  CHECK(r.stuckReason == "dead end: no site of S \\ P is attachable under alg2");
  CHECK(r.rounds == std::vector<std::vector<Cell>>{{{0, 1}}});
  // The greedy's order to that dead end is a counterexample to alg2.
  REQUIRE(r.deadEndTrace);
  CHECK(*r.deadEndTrace == std::vector<Cell>{{0, 1}});
  // alg2-fixed completes it.
  const auto fixed = rules("alg2-fixed", s);
  const Schedule f = scheduleRounds(s, *fixed, "alg2-fixed", {});
  CHECK(f.complete);
  CHECK(f.rounds.size() == 2);
}

TEST_CASE("a dead end the greedy schedule reaches beyond the exact search is a counterexample") {
  // A U of 44 cells, more than the exact search takes: alg2 read literally locks rows so that
  // the greedy order dead-ends. The trace must replay, step by step, to a dead end.
  const std::string grid =
      "##......##\n##......##\n##......##\n##......##\n##......##\n##......##\n"
      "##########\n####M#####\n";
  const ShapeMap s = shape(grid);
  REQUIRE(s.size() == 44);
  const auto alg2 = rules("alg2", s);
  const Schedule r = scheduleRounds(s, *alg2, "alg2", {});
  CHECK_FALSE(r.complete);
  CHECK_FALSE(r.provenImpossible);
  REQUIRE(r.deadEndTrace);
  const auto replayed = cairn::verifier::replay(s, *alg2, *r.deadEndTrace);
  CHECK_FALSE(replayed.refused);
  REQUIRE(replayed.violations.size() == 1);
  CHECK(replayed.violations[0].kind == cairn::verifier::Property::DeadEnd);
  CHECK(replayed.structure == r.stuckStructure);
  // row finishes the same design: no dead end is reported where there is none.
  const auto row = rules("row", s);
  const Schedule ok = scheduleRounds(s, *row, "row", {});
  CHECK(ok.complete);
  CHECK_FALSE(ok.deadEndTrace);
}

TEST_CASE("the default design: row with 1, 2, 3 robots") {
  const std::string tee = "######\n######\n..##..\n..M#..\n";
  CHECK(schedule(tee, "row", 1).rounds.size() == 15);
  const Schedule k2 = schedule(tee, "row", 2);
  CHECK(k2.rounds.size() == 8);  // the lower bound ceil(15 / 2), found by the exact search
  CHECK(k2.optimal);
  const Schedule k3 = schedule(tee, "row", 3);
  CHECK(k3.rounds.size() == 6);  // one more than ceil(15 / 3): the stem admits 2 per round
  CHECK(k3.optimal);
  CHECK(k3.method == ScheduleMethod::Exact);
}

TEST_CASE("a state budget of 1 falls back to greedy and says so") {
  const ShapeMap s = shape("M####\n");
  const auto row = rules("row", s);
  ScheduleOptions o;
  o.robots = 2;
  o.maxStates = 1;
  const Schedule r = scheduleRounds(s, *row, "row", o);
  CHECK(r.complete);
  CHECK(r.budgetHit);
  CHECK_FALSE(r.optimal);
  CHECK(r.method == ScheduleMethod::Greedy);
  CHECK(r.note == "greedy: the exact search stopped at its budget of 1 states");
}

TEST_CASE("transitive reduction with Boost Graph") {
  // A chain with every shortcut: only the chain stays.
  CHECK(transitiveReduction(4, {{0, 1}, {1, 2}, {0, 2}, {2, 3}, {0, 3}, {1, 3}}) ==
        Edges{{0, 1}, {1, 2}, {2, 3}});
  // A diamond with its diagonal: the diagonal goes.
  CHECK(transitiveReduction(4, {{0, 1}, {0, 2}, {1, 3}, {2, 3}, {0, 3}}) ==
        Edges{{0, 1}, {0, 2}, {1, 3}, {2, 3}});
  CHECK(transitiveReduction(3, {}).empty());
  CHECK(longestChainLayers(4, {{0, 1}, {0, 2}, {1, 3}, {2, 3}}) ==
        std::vector<std::size_t>{0, 1, 1, 2});
}

TEST_CASE("partial order of small designs against hand-computed relations") {
  {
    // A bar from its end: a chain, every pair ordered; 4 states.
    const ShapeMap s = shape("M###\n");
    const PartialOrder o = computePartialOrder(s, *rules("row", s));
    CHECK(o.complete);
    CHECK(o.states == 4);
    CHECK(o.precedes == Edges{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}});
    CHECK(o.reduction == Edges{{0, 1}, {1, 2}, {2, 3}});
  }
  {
    // 2x2 square, marker (0, 0): (1, 1) follows (1, 0) or (0, 1), neither always, so only the
    // marker precedes. States: {M}, +E, +N, +E+N, +E+NE, +N+NE, all = 7.
    const ShapeMap s = shape("##\nM#\n");
    const PartialOrder o = computePartialOrder(s, *rules("row", s));
    CHECK(o.states == 7);
    CHECK(o.precedes == Edges{{0, 1}, {0, 2}, {0, 3}});
    CHECK(o.reduction == o.precedes);
  }
  {
    // 2x3 under row, indices (0, 0) 0, (1, 0) 1, (2, 0) 2, (0, 1) 3, (1, 1) 4, (2, 1) 5. By hand:
    // (2, 0) needs (1, 0): reached from (2, 1) alone, its north neighbour disagrees (row y = 0
    // holds the marker and neither (1, 0) nor (3, 0) holds a block). Nothing else is forced:
    // (2, 1) comes from (1, 1) via (0, 1) or from (2, 0); (1, 1) from (1, 0) or (0, 1).
    const ShapeMap s = shape("###\nM##\n");
    const PartialOrder o = computePartialOrder(s, *rules("row", s));
    CHECK(o.complete);
    CHECK(o.precedes == Edges{{0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}, {1, 2}});
    CHECK(o.reduction == Edges{{0, 1}, {0, 3}, {0, 4}, {0, 5}, {1, 2}});
    // physical refuses only blocked sites: M, (0, 1), (1, 1), (2, 1), (2, 0) is allowed (it
    // leaves (1, 0) blocked, a violation, but a reachable state), so only the marker precedes.
    const PartialOrder p = computePartialOrder(s, *rules("physical", s));
    CHECK(p.precedes == Edges{{0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}});
  }
  {
    // The protocol path: alg2 on the L-tromino reaches only {M} and {M, (0, 1)}.
    const ShapeMap s = shape("##\nM.\n");
    const PartialOrder o = computePartialOrder(s, *rules("alg2", s));
    CHECK(o.states == 2);
    CHECK(o.protocolStates == 2);
    CHECK(o.precedes == Edges{{0, 1}});
  }
  {
    // The cap: 2 states allowed, the bar has 4.
    const ShapeMap s = shape("M###\n");
    PartialOrderOptions opts;
    opts.maxStates = 2;
    CHECK_FALSE(computePartialOrder(s, *rules("row", s), opts).complete);
  }
}

TEST_CASE("partial order: the layered search's threads change nothing") {
  // The enumeration runs on verifier/LayeredSearch.h with a listener that keeps one accumulator
  // per thread and merges them at each layer end.
  for (const char* name : {"row", "alg2", "adjacent"}) {
    INFO(name);
    const ShapeMap s = shape("###\n#M#\n##.\n");
    PartialOrderOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const PartialOrder a = computePartialOrder(s, *rules(name, s), one);
    const PartialOrder b = computePartialOrder(s, *rules(name, s), two);
    CHECK(a.complete);
    CHECK(a.precedes == b.precedes);
    CHECK(a.reduction == b.reduction);
    CHECK(a.states == b.states);
    CHECK(a.protocolStates == b.protocolStates);
    CHECK(a.layers == b.layers);
  }
}

TEST_CASE("partial order as Graphviz DOT") {
  const ShapeMap s = shape("M##\n");
  const PartialOrder o = computePartialOrder(s, *rules("row", s));
  CHECK(cairn::reports::partialOrderDot(o, "bar") ==
        "// the partial order of attachment: an edge a -> b means a is attached before b in\n"
        "// every order the rule set allows (transitive reduction)\n"
        "digraph partial_order {\n"
        "  label=\"bar\";\n"
        "  node [shape=box, fontname=\"sans-serif\"];\n"
        "  n0 [label=\"(0, 0)\"];\n"
        "  n1 [label=\"(1, 0)\"];\n"
        "  n2 [label=\"(2, 0)\"];\n"
        "  n0 -> n1;\n"
        "  n1 -> n2;\n"
        "}\n");
  const std::string svg = cairn::reports::partialOrderSvg(o, "bar");
  CHECK(svg.find(">(2, 0)</text>") != std::string::npos);
  CHECK(svg.find("marker-end=\"url(#arrow)\"") != std::string::npos);
}

TEST_CASE("cairn plan --json carries SPEC's fields") {
  const auto r = runCairn("plan " + sourcePath("shapes/default.shape") + " --rules row --json");
  REQUIRE(r.exitCode == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["rules"] == "row");
  CHECK(j["rounds"] == 15);
  REQUIRE(j["drops"].size() == 15);
  for (const auto& d : j["drops"]) {
    CHECK(d["site"].is_array());
    CHECK(d["round"].is_number_integer());
    CHECK(d["ok"] == true);
    CHECK(d["path_length"].get<double>() > 0);
  }
  CHECK(j["drops"][0]["site"] == nlohmann::json::parse("[1, 0]"));
  CHECK(j["robots"] == 1);
  CHECK(j["optimal"] == true);
  CHECK(j["method"] == "greedy");
  CHECK(j["failure"].is_null());
  CHECK(j["robot"]["gripper_mode"] == "overhead");
  CHECK(j["schedule"].size() == 15);
}

TEST_CASE("cairn plan exit codes and messages") {
  const std::string tee = sourcePath("shapes/default.shape");
  const std::string svg = "/tmp/cairn_test_plan_out.svg", dot = "/tmp/cairn_test_plan_out.dot";
  std::remove(svg.c_str());
  std::remove(dot.c_str());
  const auto ok = runCairn("plan " + tee + " --robots 2 --svg " + svg + " --order-dot " + dot);
  CHECK(ok.exitCode == 0);
  CHECK(ok.out.find("ok: 8 rounds, order optimal") != std::string::npos);
  CHECK(ok.out.find("15 of 15 drops planned") != std::string::npos);
  CHECK(ok.out.find("partial order: 30 pairs, 15 edges after transitive reduction, from 675 "
                    "reachable partial structures") != std::string::npos);
  CHECK(cairn::test::slurp(svg).rfind("<svg", 0) == 0);
  CHECK(cairn::test::slurp(dot).find("digraph partial_order") != std::string::npos);

  const std::string tromino = writeTemp("ltromino.shape", "##\nM.\n");
  const auto stuck = runCairn("plan " + tromino + " --rules alg2 --svg " + svg + ".2");
  CHECK(stuck.exitCode == 1);
  CHECK(stuck.out.find("no complete order: stuck at the partial structure (0, 0) (0, 1): dead "
                       "end: no site of S \\ P is attachable under alg2") != std::string::npos);
  // The dead end comes with the line that replays it, and that line shows the dead end.
  const std::string replayLine = "replay it: " + std::string(CAIRN_BINARY) + " replay " + tromino +
                                 " --rules alg2 --trace \"0,1\"";
  CHECK(stuck.out.find(replayLine + "\n") != std::string::npos);
  const auto replayed = runCairn("replay " + tromino + " --rules alg2 --trace \"0,1\"");
  CHECK(replayed.exitCode == 1);
  CHECK(replayed.out.find("dead end") != std::string::npos);
  const auto stuckJson = runCairn("plan " + tromino + " --rules alg2 --json");
  const auto doc = nlohmann::json::parse(stuckJson.out);
  CHECK(doc["failure"]["counterexample"] ==
        nlohmann::json::parse(R"({"kind": "dead_end", "trace": [[0, 1]]})"));

  // Progress starts with the schedule's first stage, not only once drops are planned: a
  // schedule whose drop checks take minutes must not be silent.
  ::setenv("CAIRN_PROGRESS_DELAY", "0", 1);
  const auto shown = runCairn("plan " + tee + " --robots 2");
  ::unsetenv("CAIRN_PROGRESS_DELAY");
  CHECK(shown.exitCode == 0);
  CHECK(shown.err.rfind("cairn plan: greedy schedule: cells placed 2 of 15\n", 0) == 0);

  const auto missing = runCairn("plan /nonexistent/x.shape");
  CHECK(missing.exitCode == 2);
  CHECK(missing.err.find("/nonexistent/x.shape") != std::string::npos);
  const auto zero = runCairn("plan " + tee + " --robots 0");
  CHECK(zero.exitCode == 2);
  CHECK(zero.err.find("--robots: expected 1 to 10000, not 0") != std::string::npos);
  const auto rulesBad = runCairn("plan " + tee + " --rules nope");
  CHECK(rulesBad.exitCode == 2);
  CHECK(rulesBad.err.find("unknown rule set 'nope'") != std::string::npos);
  const auto marker = runCairn("plan " + tee + " --marker 9,9");
  CHECK(marker.exitCode == 2);
  CHECK(marker.err.find("--marker (9, 9) is not a cell of the design") != std::string::npos);
  const std::string robot = writeTemp("robot.json", "{\"wheel\": 1}");
  const auto badRobot = runCairn("plan " + tee + " --robot " + robot);
  CHECK(badRobot.exitCode == 2);
  CHECK(badRobot.err.find("unknown robot model key 'wheel'") != std::string::npos);
  // The partial order's cap: exit 3 when the plan itself holds.
  const auto capped = runCairn("plan " + tee + " --order-dot " + dot + " --order-max-states 10");
  CHECK(capped.exitCode == 3);
  CHECK(capped.out.find("INCOMPLETE: the state cap was reached") != std::string::npos);
  std::remove(svg.c_str());
  std::remove(dot.c_str());
}

namespace {

// The document without what the clock decides: every "..._seconds" field, at any depth.
nlohmann::json withoutSeconds(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      if (k.size() >= 8 && k.compare(k.size() - 8, 8, "_seconds") == 0) continue;
      out[k] = withoutSeconds(it.value());
    }
    return out;
  }
  if (j.is_array())
    for (auto& e : j) e = withoutSeconds(e);
  return j;
}

}  // namespace

TEST_CASE("cairn plan --threads: the plan does not depend on the search threads") {
  // Designs whose exact schedule search runs (thousands of states on the squares), under rule
  // sets with and without protocol state, and one with the partial order too.
  const std::vector<std::string> runs = {
      sourcePath("shapes/default.shape") + " --rules row --robots 3 --order-dot /dev/null",
      sourcePath("shapes/paper/square-05.shape") + " --rules row --robots 2",
      sourcePath("shapes/paper/square-06.shape") + " --rules alg1 --variant 1B --robots 2",
      sourcePath("shapes/paper/square-06.shape") + " --rules row --robots 3",
  };
  for (const std::string& run : runs) {
    INFO(run);
    const auto one = runCairn("plan " + run + " --json --threads 1");
    const auto two = runCairn("plan " + run + " --json --threads 2");
    REQUIRE(one.exitCode == 0);
    REQUIRE(two.exitCode == 0);
    const nlohmann::json a = withoutSeconds(nlohmann::json::parse(one.out));
    CHECK(a["exact_states"].get<std::uint64_t>() > 100);
    CHECK(a == withoutSeconds(nlohmann::json::parse(two.out)));
  }
  const auto bad = runCairn("plan " + sourcePath("shapes/default.shape") + " --threads many");
  CHECK(bad.exitCode == 2);
}

TEST_CASE(
    "cairn plan --max-memory stops the exact schedule search: the greedy kept, with the note") {
  const std::string base =
      "plan " + sourcePath("shapes/default.shape") + " --rules row --robots 3 --json";
  const auto free = runCairn(base);
  REQUIRE(free.exitCode == 0);
  const auto f = nlohmann::json::parse(free.out);
  REQUIRE(f["method"] == "exact");
  REQUIRE(f["rounds"] == 6);
  const auto capped = runCairn(base + " --max-memory 1M");
  CHECK(capped.exitCode == 0);  // the greedy's plan is complete: only its optimality is open
  const auto c = nlohmann::json::parse(capped.out);
  CHECK(c["method"] == "greedy");
  CHECK(c["rounds"] == 7);
  CHECK(c["optimal"] == false);
  CHECK(c["note"] == "greedy: the exact search stopped at its memory limit of 1048576 bytes");
  const auto bad = runCairn(base + " --max-memory lots");
  CHECK(bad.exitCode == 2);
}
