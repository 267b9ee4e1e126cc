// The directed search (verifier/DirectedSearch.h) and its place in auto's portfolio
// (verifier/symbolic/Portfolio.h): its counterexamples replay under the rule set and are never
// shorter than explicit search's shortest ones; it finds none where explicit search proves the
// rule set correct; and it reaches the deep dead ends of the literal `alg2` that breadth-first
// search and BMC do not (the 208-cell U after 79 attachments, the 459-cell spiral whose states no
// explicit key holds).

#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geometry/Polyominoes.h"
#include "geometry/ShapeParser.h"
#include "tests/CliDocument.h"
#include "tests/CliRunner.h"
#include "tests/ShapeLibrary.h"
#include "tests/TempDir.h"
#include "verifier/DirectedSearch.h"
#include "verifier/Explorer.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"
#include "verifier/symbolic/Portfolio.h"

using namespace cairn;
using namespace cairn::verifier;
using cairn::test::q;
using geometry::Cell;

namespace {

// The trace replays, every step permitted, to a state that violates the property it names.
void checkReplays(const geometry::ShapeMap& design, const RuleSet& rules,
                  const Counterexample& cx) {
  const ReplayResult r = replay(design, rules, cx.trace);
  REQUIRE_FALSE(r.refused);
  bool named = false;
  for (const Violation& v : r.violations) named |= v.kind == cx.kind;
  CHECK(named);
  CHECK_FALSE(cx.shortest);
}

DirectedSearchResult directed(const geometry::ShapeMap& design, const RuleSet& rules,
                              std::uint64_t walks) {
  DirectedSearchOptions o;
  o.maxWalks = walks;
  return searchDirected(design, rules, o);
}

}  // namespace

TEST_CASE("the directed search agrees with explicit search on every design of up to 8 cells",
          "[directed]") {
  // Every free polyomino of 1-8 cells, holes included, every marker; the literal alg2 (which
  // fails on most of them), physical, and row (correct on most of them).
  for (const char* name : {"alg2", "physical", "row"}) {
    std::size_t found = 0, failing = 0, correct = 0;
    for (int n = 1; n <= 8; ++n) {
      geometry::forEachFreePolyomino(
          n, geometry::HoleClass::All, [&](const std::vector<Cell>& cells) {
            for (const Cell m : cells) {
              std::vector<Cell> shifted;
              for (const Cell c : cells) shifted.push_back({c.x - m.x, c.y - m.y});
              const geometry::ShapeMap design(shifted);
              const auto rules = ruleSetNamed(name).make(design, "");
              SearchOptions search;
              search.threads = 1;
              const Verification e = explore(design, *rules, name, search);
              REQUIRE(e.verdict != Verdict::Incomplete);
              const DirectedSearchResult d = directed(design, *rules, 40);
              INFO(name << " on " << n << " cells, marker " << geometry::toString(m));
              if (e.verdict == Verdict::Correct) {
                ++correct;
                // Never a counterexample where explicit search proves.
                CHECK(d.verdict == Verdict::Incomplete);
                CHECK(d.limit == Limit::Engine);
                CHECK_FALSE(d.counterexample);
              } else {
                ++failing;
              }
              if (d.counterexample) {
                ++found;
                REQUIRE(e.verdict == Verdict::Counterexample);
                checkReplays(design, *rules, *d.counterexample);
                CHECK(d.counterexample->trace.size() >= e.counterexample->trace.size());
              }
            }
          });
    }
    INFO(name << ": " << failing << " failing design-marker pairs, " << correct << " correct, "
              << found << " found by the directed search");
    // Not vacuous: both answers occur (row fails on none of these), and the walks find most of
    // the failures.
    CHECK(correct > 0);
    if (std::string(name) != "row") CHECK(failing > 0);
    CHECK(found * 10 >= failing * 9);
  }
}

TEST_CASE("the directed search reaches the literal alg2's deep dead ends", "[directed]") {
  for (const auto& [file, depth] :
       {std::pair<const char*, std::size_t>{"shapes/real-size/u-20x20.shape", 79},
        {"shapes/real-size/spiral-corridor-3-wide-459.shape", 23},
        {"shapes/real-size/spiral-corridor-3-wide-171.shape", 23}}) {
    INFO(file);
    const auto design = geometry::readShapeFile(test::sourcePath(file));
    const auto rules = ruleSetNamed("alg2").make(design, "");
    const DirectedSearchResult d = directed(design, *rules, 1000);
    REQUIRE(d.verdict == Verdict::Counterexample);
    REQUIRE(d.counterexample);
    CHECK(d.counterexample->kind == Property::DeadEnd);
    // At least as deep as the dead end that breadth-first search finds on the smaller cuts.
    CHECK(d.counterexample->trace.size() >= depth);
    checkReplays(design, *rules, *d.counterexample);
  }
  // Where the rule set is correct, every walk completes the design: no answer, limit engine.
  const auto square = geometry::readShapeFile(test::sourcePath("shapes/paper/square-10.shape"));
  const auto rules = ruleSetNamed("alg2").make(square, "");
  const DirectedSearchResult none = directed(square, *rules, 200);
  CHECK(none.verdict == Verdict::Incomplete);
  CHECK(none.limit == Limit::Engine);
  CHECK(none.walks == 200);
  CHECK(none.attachments == 200u * (square.size() - 1));
}

TEST_CASE("auto reports the directed search's counterexample as not shown to be shortest",
          "[directed]") {
  const std::string file = test::sourcePath("shapes/real-size/u-20x20.shape");
  const test::TempDir dir("cairn_directed");
  const std::string out = dir / "u.json", err = dir / "u.err";
  const int status = std::system(("timeout -k 5 60 " + q(CAIRN_BINARY) + " verify " + q(file) +
                                  " --rules alg2 --json --max-memory 2G --time-limit 30 >" +
                                  q(out) + " 2>" + q(err))
                                     .c_str());
  INFO(test::slurp(err));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
  const auto doc = nlohmann::json::parse(test::slurp(out));
  CHECK(doc["verdict"] == "counterexample");
  CHECK(doc["engine"] == "directed");
  CHECK(doc["counterexample"]["kind"] == "dead_end");
  CHECK(doc["counterexample"]["shortest"] == false);
  CHECK(doc["directed"]["walks"].get<int>() >= 1);
  CHECK(doc["states"] == doc["counterexample"]["trace"].size() + 1);
  CHECK_THAT(test::slurp(err), Catch::Contains("auto: directed search answered first: "
                                               "counterexample (dead_end, "));
  // Replayed by the command a user would type.
  std::string trace;
  for (const auto& c : doc["counterexample"]["trace"])
    trace += (trace.empty() ? "" : " ") + c[0].dump() + "," + c[1].dump();
  const int replayed = std::system((q(CAIRN_BINARY) + " replay " + q(file) +
                                    " --rules alg2 --trace \"" + trace + "\" --json >/dev/null")
                                       .c_str());
  REQUIRE(WIFEXITED(replayed));
  CHECK(WEXITSTATUS(replayed) == 1);
}
