// The exact schedule search on the layered search (planner/ScheduleModel.h) against the search it
// replaced: ConstructionOrder.cpp's own breadth-first loop by round, kept here verbatim in its
// logic (a `seen` set over every layer, the bound layer + 1 + ceil(remaining / K) >= best, the
// first complete node in discovery order) as the reference. On seeded random designs (holes and
// ragged rows included), under every built-in rule set and variant (Alg 2's protocol state
// included), for K = 1 to 4 robots and for both the bound of no schedule and the greedy's, both
// must agree on whether a shorter schedule exists, on its rounds (the same schedule among the
// shortest, so plan's output does not change) and on the rounds generated, which the state
// budget counts; the new one's rounds must form a valid schedule. And its limits end it as the
// old one's did.

#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "geometry/ShapeMap.h"
#include "geometry/ShapeParser.h"
#include "planner/ConstructionOrder.h"
#include "planner/ScheduleModel.h"
#include "planner/ScheduleProblem.h"
#include "tests/RandomDesign.h"
#include "verifier/DesignMasks.h"
#include "verifier/RuleSet.h"

using cairn::geometry::Cell;
using cairn::geometry::ShapeMap;
using namespace cairn::planner::schedule;

namespace {

using cairn::test::randomDesign;

struct OldResult {
  bool found = false;  // a schedule shorter than `best`, in `rounds`
  std::vector<std::vector<Cell>> rounds;
  std::uint64_t generated = 0;  // Schedule::statesExplored
  bool budgetHit = false;
  std::size_t nodes = 0;  // its `seen` set's size at the end
};

// The old exact search: breadth-first by round over nodes, each node expanded in the first
// round that reaches it, stopping at the first complete node it generates; the schedule read off
// the parent links.
OldResult oldExactSearch(const ScheduleProblem& e, unsigned robots, std::size_t best,
                         std::uint64_t maxStates) {
  struct Record {
    Node node;
    std::size_t parent = 0;
    std::vector<std::size_t> round;
  };
  const std::size_t n = e.cells();
  std::vector<std::vector<Record>> layers(1);
  layers[0].push_back({e.initial(), 0, {}});
  RoundEnumerator rounds(e, robots);
  std::set<std::pair<std::vector<Word>, std::vector<std::string>>> seen;
  const auto id = [&](const Node& x) {
    return std::make_pair(std::vector<Word>(x.p.w.begin(), x.p.w.end()), x.protocols);
  };
  seen.insert(id(layers[0][0].node));
  OldResult r;
  for (std::size_t layer = 0; !layers[layer].empty(); ++layer) {
    std::vector<Record> next;
    bool found = false;
    for (std::size_t i = 0; i < layers[layer].size() && !found && !r.budgetHit; ++i) {
      rounds.run(layers[layer][i].node,
                 [&](const std::vector<std::size_t>& round, const SubsetEntry& full) {
                   if (maxStates != 0 && ++r.generated > maxStates) {
                     r.budgetHit = true;
                     return false;
                   }
                   if (maxStates == 0) ++r.generated;
                   const std::size_t remaining = n - full.p.count();
                   if (layer + 1 + (remaining + robots - 1) / robots >= best) return true;
                   Record x{{full.p, full.protocols}, i, round};
                   if (remaining == 0) {
                     next.assign(1, std::move(x));
                     found = true;
                     return false;
                   }
                   if (seen.insert(id(x.node)).second) next.push_back(std::move(x));
                   return true;
                 });
    }
    r.nodes = seen.size();
    if (r.budgetHit) return r;
    layers.push_back(std::move(next));
    if (found) {
      r.found = true;
      std::size_t idx = 0;
      for (std::size_t l = layer + 1; l > 0; --l) {
        std::vector<Cell> cells;
        for (std::size_t site : layers[l][idx].round) cells.push_back(e.design().cells()[site]);
        r.rounds.push_back(cells);
        idx = layers[l][idx].parent;
      }
      std::reverse(r.rounds.begin(), r.rounds.end());
      return r;
    }
  }
  return r;
}

std::size_t greedyRounds(const ShapeMap& d, const cairn::verifier::RuleSet& rules,
                         unsigned robots) {
  cairn::planner::ScheduleOptions o;
  o.robots = robots;
  o.exactMaxCells = 0;  // the greedy alone
  const cairn::planner::Schedule s = cairn::planner::scheduleRounds(d, rules, "", o);
  return s.complete ? s.rounds.size() : std::numeric_limits<std::size_t>::max();
}

}  // namespace

TEST_CASE("the exact schedule search on the layered search agrees with the old search") {
  std::mt19937 rng(20261224);
  std::size_t runs = 0, found = 0, none = 0, stateful = 0, shorterThanGreedy = 0;
  for (int i = 0; i < 40; ++i) {
    const ShapeMap d = randomDesign(rng, 3 + i % 10);
    for (const cairn::verifier::RuleSetInfo& info : cairn::verifier::ruleSets()) {
      std::vector<std::string> variants = info.variantNames();
      if (variants.empty()) variants.push_back("");
      for (const std::string& variant : variants) {
        std::unique_ptr<cairn::verifier::RuleSet> rules;
        try {
          rules = info.make(d, variant);
        } catch (const std::invalid_argument&) {
          continue;  // e.g. 1A on a design without a marker edge
        }
        const ScheduleProblem e(d, *rules);
        for (unsigned robots = 1; robots <= 4; ++robots) {
          const std::size_t greedy = greedyRounds(d, *rules, robots);
          for (const std::size_t best : {std::numeric_limits<std::size_t>::max(), greedy}) {
            INFO("design " << i << " (" << d.size() << " cells) under " << info.name
                           << (variant.empty() ? "" : ":" + variant) << ", " << robots
                           << " robots, bound " << best);
            const OldResult old = oldExactSearch(e, robots, best, 0);
            cairn::planner::ScheduleOptions o;
            o.robots = robots;
            o.maxStates = 0;
            o.threads = 1 + static_cast<unsigned>(runs % 2);
            const ExactResult now = exactSchedule(e, o, best);
            ++runs;
            REQUIRE(now.limit == cairn::verifier::Limit::None);
            REQUIRE(now.found == old.found);
            // The same count, and among the shortest schedules the same one.
            CHECK(now.states == old.generated);
            if (e.protocolBytes() != 0) ++stateful;
            if (!now.found) {
              ++none;
              continue;
            }
            ++found;
            if (old.rounds.size() < greedy) ++shorterThanGreedy;
            CHECK(now.rounds == old.rounds);
            CHECK(cairn::planner::checkSchedule(d, *rules, robots, now.rounds) == "");
            // A budget ends both at the same point: below the count both stop, at it neither.
            if (old.generated > 1) {
              o.maxStates = old.generated - 1;
              const ExactResult cut = exactSchedule(e, o, best);
              CHECK(oldExactSearch(e, robots, best, o.maxStates).budgetHit);
              CHECK(cut.limit == cairn::verifier::Limit::States);
              CHECK_FALSE(cut.found);
              CHECK(cut.states == o.maxStates + 1);
              o.maxStates = old.generated;
              const ExactResult enough = exactSchedule(e, o, best);
              CHECK_FALSE(oldExactSearch(e, robots, best, o.maxStates).budgetHit);
              CHECK(enough.found);
              CHECK(enough.rounds == old.rounds);
            }
          }
        }
      }
    }
  }
  // Not vacuous: schedules found and not found, stateful rule sets, greedy schedules beaten.
  CHECK(found > 100);
  CHECK(none > 0);
  CHECK(stateful > 0);
  CHECK(shorterThanGreedy > 0);
  WARN(runs << " searches: " << found << " found a schedule, " << none << " none, " << stateful
            << " under a stateful rule set, " << shorterThanGreedy << " beat the greedy");
}

TEST_CASE("the exact schedule's choice does not depend on the number of threads") {
  std::mt19937 rng(7);
  for (int i = 0; i < 10; ++i) {
    const ShapeMap d = randomDesign(rng, 8 + i % 5);
    for (const char* name : {"row", "alg2"}) {
      const auto rules = cairn::verifier::ruleSetNamed(name).make(d, "");
      const ScheduleProblem e(d, *rules);
      cairn::planner::ScheduleOptions o;
      o.robots = 2;
      o.threads = 1;
      const ExactResult one = exactSchedule(e, o, std::numeric_limits<std::size_t>::max());
      o.threads = 2;
      const ExactResult two = exactSchedule(e, o, std::numeric_limits<std::size_t>::max());
      CHECK(one.found == two.found);
      CHECK(one.rounds == two.rounds);
      CHECK(one.states == two.states);
    }
  }
}

namespace {

const ShapeMap& limitDesign() {
  // 4 x 4 with the marker in a corner: small enough for the exact search, large enough that it
  // needs more than a handful of states (checked below), which is what the limits cut.
  static const ShapeMap d = [] {
    std::vector<Cell> cells;
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) cells.push_back({x, y});
    return ShapeMap(cells).withMarkerAt({0, 0});
  }();
  return d;
}

}  // namespace

TEST_CASE("the exact schedule search's limits end it as before: the greedy kept, with the note") {
  const ShapeMap& d = limitDesign();
  const auto rules = cairn::verifier::ruleSetNamed("row").make(d, "");
  const ScheduleProblem e(d, *rules);
  cairn::planner::ScheduleOptions o;
  o.robots = 3;
  const ExactResult full = exactSchedule(e, o, std::numeric_limits<std::size_t>::max());
  REQUIRE(full.limit == cairn::verifier::Limit::None);
  REQUIRE(full.states > 10);

  SECTION("states") {
    o.maxStates = 5;
    const ExactResult r = exactSchedule(e, o, std::numeric_limits<std::size_t>::max());
    CHECK(r.limit == cairn::verifier::Limit::States);
    CHECK_FALSE(r.found);
    // Through scheduleRounds: the greedy's rounds, not optimal, with the budget note.
    const cairn::planner::Schedule s = cairn::planner::scheduleRounds(d, *rules, "row", o);
    if (s.lowerBound != s.rounds.size()) {
      CHECK(s.budgetHit);
      CHECK(s.method == cairn::planner::ScheduleMethod::Greedy);
      CHECK_FALSE(s.optimal);
      CHECK(s.note == "greedy: the exact search stopped at its budget of 5 states");
    }
  }
  SECTION("time") {
    o.timeLimitSeconds = 1e-9;
    const ExactResult r = exactSchedule(e, o, std::numeric_limits<std::size_t>::max());
    CHECK(r.limit == cairn::verifier::Limit::Time);
    CHECK_FALSE(r.found);
  }
  SECTION("cancel") {
    std::atomic<bool> cancel{true};
    o.cancel = &cancel;
    const ExactResult r = exactSchedule(e, o, std::numeric_limits<std::size_t>::max());
    CHECK(r.limit == cairn::verifier::Limit::Interrupted);
    CHECK_FALSE(r.found);
  }
  SECTION("memory") {
    o.maxMemoryBytes = 1;
    const ExactResult r = exactSchedule(e, o, std::numeric_limits<std::size_t>::max());
    CHECK(r.limit == cairn::verifier::Limit::Memory);
    CHECK_FALSE(r.found);
    const cairn::planner::Schedule s = cairn::planner::scheduleRounds(d, *rules, "row", o);
    if (s.lowerBound != s.rounds.size()) {
      CHECK(s.budgetHit);
      CHECK(s.budgetLimit == cairn::verifier::Limit::Memory);
      CHECK(s.method == cairn::planner::ScheduleMethod::Greedy);
      CHECK_FALSE(s.optimal);
      CHECK(s.note == "greedy: the exact search stopped at its memory limit of 1 bytes");
    }
  }
}

// The model's own tables (one entry per node met, like the old loop's `seen` set, and each
// layer's discoveries) are counted with the layered search's pool against maxMemoryBytes: what
// the search counted covers at least the node keys the old loop held (without the model's
// tables, the pool holds the layers compressed, a few bytes a state, and falls short).
TEST_CASE("the exact schedule search counts its own tables against the memory limit") {
  const ShapeMap d = cairn::geometry::readShapeFile(std::string(CAIRN_SOURCE_DIR) +
                                                    "/shapes/paper/square-06.shape");
  const auto rules = cairn::verifier::ruleSetNamed("alg1").make(d, "1B");
  const ScheduleProblem e(d, *rules);
  cairn::planner::ScheduleOptions o;
  o.robots = 2;
  o.maxStates = 0;
  const OldResult old = oldExactSearch(e, 2, std::numeric_limits<std::size_t>::max(), 0);
  const ExactResult full = exactSchedule(e, o, std::numeric_limits<std::size_t>::max());
  REQUIRE(full.limit == cairn::verifier::Limit::None);
  REQUIRE(full.states == old.generated);
  REQUIRE(old.nodes > 1000);  // large enough that its tables outweigh the pool's blocks
  INFO("nodes " << old.nodes << ", counted " << full.memoryBytes << " bytes");
  const std::size_t keyBytes = sizeof(Word) * (cairn::verifier::paddedWordsFor(e.cells()) + 1);
  CHECK(full.memoryBytes >= old.nodes * 4 * keyBytes);
}
