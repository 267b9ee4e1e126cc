#pragma once
// Construction orders for K robots: a schedule of rounds. A round is a set R of
// at most K sites that K robots may attach in any order, or at once: every site of R is
// attachable in P, and for every Q ⊂ R and r ∈ R \ Q, r is still attachable in P ∪ Q (with the
// protocol state of every order of Q, for rule sets that carry one). The schedule also never
// passes through a partial structure the verifier would flag as `blocked` or `trapped` (SPEC §3):
// such a site can never be filled, or no robot can reach it, so no plan may rely on an order that
// goes there. Every P ∪ Q of every round is checked.
//
// Minimising the number of rounds: for designs of at most `exactMaxCells` cells a breadth-first
// search over partial structures by round, a model on the layered search (planner/
// ScheduleModel.h: a structure is expanded in the first round that reaches it, states whose
// remaining blocks cannot beat the greedy schedule pruned with the bound ceil(remaining / K));
// beyond that, or
// when the state budget runs out, the greedy schedule: at each step the largest valid round, ties
// broken by the sites' distance from the marker through the design (growing outward keeps the
// approach to each site open for a robot wider than a block), then by row-major order.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "verifier/RuleSet.h"
#include "verifier/SearchLimits.h"

namespace cairn::planner {

enum class ScheduleMethod { Exact, Greedy };
std::string toString(ScheduleMethod m);  // "exact" | "greedy"

// The strategies scheduleRounds runs, in this order (ConstructionOrder.cpp, kStrategies): each is
// tried on the problem with its budget and may replace the schedule so far.
// - Greedy: the preferred valid round at each step (budget: greedyCandidates per step).
// - Exact: breadth-first by round for fewer rounds, when the greedy misses the lower bound and
//   the design has at most exactMaxCells cells (budget: maxStates).
// - DropAwareSearch: when roundFeasible is set and a round fails it, depth-first over rounds that
//   pass (budget: feasibilityBudget, at most 2000 for several robots).
// - OneRobotCompaction: several robots and a failed round: the one-robot drop-feasible schedule
//   grouped into rounds, kept when it beats the drop-aware search.
enum class ScheduleStrategy : std::uint8_t { Greedy, Exact, DropAwareSearch, OneRobotCompaction };
std::string_view toString(ScheduleStrategy s);  // "greedy", "exact", ...

// Where a schedule's rounds come from: the strategy that produced them, the budget it had (0:
// none) and how much of it it used (states or rounds checked), and every strategy that ran.
struct ScheduleProvenance {
  ScheduleStrategy strategy = ScheduleStrategy::Greedy;
  std::uint64_t budget = 0;
  std::uint64_t used = 0;
  std::vector<ScheduleStrategy> tried;
};

// The shared limits (verifier/SearchLimits.h) bound the exact search, which runs on the layered
// search (planner/ScheduleModel.h): maxStates counts the partial structures it generates, one per
// valid round from a node it expands (2 million unless set); memory, time and an interruption end
// it as the budget does; its progress reports are the layered search's (`layer` is the round
// being expanded). The greedy and drop-aware searches have their own budgets below.
struct ScheduleOptions : verifier::SearchLimits {
  ScheduleOptions() { maxStates = 2000000; }
  unsigned robots = 1;                  // K >= 1
  unsigned threads = 1;                 // the exact search's; its result does not depend on them
  std::size_t exactMaxCells = 40;       // exact search only up to this many design cells
  // Greedy: candidate rounds examined per step before taking the best found (they come in
  // row-major order, so the first candidate is the row-major first-fit round).
  std::uint64_t greedyCandidates = 4096;
  // Optional physical check of a candidate round (BuildPlan passes "every drop of the round
  // can be planned"): `placed` is P, row-major, `round` the round's sites. When set and the
  // rule-level schedule has a round that fails it, the schedule is searched again depth-first
  // with backtracking, candidates in the greedy's preference order, taking only rounds that
  // pass; the exact search itself ignores it (it would cost a drop plan per transition).
  std::function<bool(const std::vector<geometry::Cell>& placed,
                     const std::vector<geometry::Cell>& round)>
      roundFeasible;
  std::uint64_t feasibilityBudget = 20000;  // roundFeasible calls of that search
  // Every stage besides the exact search (which reports through `progress`) calls this, on the
  // calling thread, each time it advances: `stage` says what runs, in words a progress line can
  // show; `done` of `total` counts its units (cells placed, rounds checked). Not paced: the
  // caller decides what to print. The drop checks behind roundFeasible can take a second each,
  // so without it a long plan is silent until its drops are planned.
  std::function<void(std::string_view stage, std::uint64_t done, std::uint64_t total)>
      stageProgress;
};

struct Schedule {
  std::string rules;
  unsigned robots = 1;
  bool complete = false;  // the rounds build the whole design
  // Every round's sites, marker-relative, row-major. The marker is placed before round 1.
  std::vector<std::vector<geometry::Cell>> rounds;
  ScheduleMethod method = ScheduleMethod::Greedy;  // the search that produced `rounds`
  bool optimal = false;  // proven minimal: exact search finished, or greedy met the lower bound
  std::size_t lowerBound = 0;      // ceil((n - 1) / K)
  std::uint64_t statesExplored = 0;  // by the exact search (0 when it did not run)
  bool budgetHit = false;            // the exact search stopped at a limit before an answer
  verifier::Limit budgetLimit = verifier::Limit::None;  // which one, when budgetHit
  std::string note;                  // how optimality was decided, in one sentence
  // When !complete: the partial structure where the schedule got stuck (row-major) and why.
  std::vector<geometry::Cell> stuckStructure;
  std::string stuckReason;
  // When the schedule got stuck at a dead end of the rule set (no site of S \ P attachable, in
  // whichever order the rounds were taken): the rounds' sites in order, an attachment sequence
  // from the marker to that dead end. It is a counterexample to the rule set (SPEC §3), not
  // necessarily a shortest one (empty when the marker alone is the dead end); none otherwise.
  std::optional<std::vector<geometry::Cell>> deadEndTrace;
  // When !complete: whether the exact search proved that no complete schedule exists at all.
  bool provenImpossible = false;
  // roundFeasible was set and the rule-level schedule failed it, so the drop-aware search ran;
  // `feasibilityChecks` counts its calls.
  bool dropAware = false;
  std::uint64_t feasibilityChecks = 0;
  ScheduleProvenance provenance;
};

// \pre rules was built for `design`. Throws std::invalid_argument when robots == 0 and
// std::length_error beyond the verifier's design size.
Schedule scheduleRounds(const geometry::ShapeMap& design, const verifier::RuleSet& rules,
                        std::string_view rulesName, const ScheduleOptions& options);

// Checks a whole schedule from the marker: every round has between 1 and K sites, satisfies the
// every-order property above and keeps every intermediate structure free of blocked and trapped
// sites. Returns "" when it does, else a sentence naming the first round and site at fault. Used
// by the tests to check scheduleRounds independently of how it searched.
std::string checkSchedule(const geometry::ShapeMap& design, const verifier::RuleSet& rules,
                          unsigned robots, const std::vector<std::vector<geometry::Cell>>& rounds);

}  // namespace cairn::planner
