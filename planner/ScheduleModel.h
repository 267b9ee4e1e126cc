#pragma once
// The exact schedule search (planner/ConstructionOrder.h) as a model on the verifier's layered
// search (verifier/LayeredSearch.h), as the partial order is (planner/PartialOrder.h): it has no
// main loop of its own, so it gets the layered search's threads, compact layers, limits and
// progress.
//
// The model: a state is a search node of the schedule (P and the protocol states the orders
// leading to it may have left) together with the number of rounds that reached it, its layer;
// its successors are the valid rounds from it (planner/ScheduleProblem.h's RoundEnumerator)
// that can still beat the schedule in hand, i.e. layer + 1 + ceil(remaining / K) < best. The
// complete structure is the model's one "violation", so the layered search stops at the first
// layer that holds it, and the rounds are read off its walk-back: round l = P_l \ P_(l-1).
//
// A node first reached in fewer rounds is not expanded again when a later layer reaches it: the
// model keeps every node's first layer (collected by its own search listener at each layer end,
// so that it does not depend on the threads' timing) and gives a state whose node is older no
// successors.
//
// Which schedule it returns among the shortest: the layered search's choice, the least complete
// key of the first complete layer, walked back through the least candidate predecessors (the
// model offers them as P minus each set of up to K of its sites, smaller sets first, then
// lexicographically). Deterministic, and independent of the number of threads.

#include <cstdint>
#include <vector>

#include "geometry/Cell.h"
#include "planner/ConstructionOrder.h"
#include "planner/ScheduleProblem.h"
#include "verifier/SearchLimits.h"

namespace cairn::planner::schedule {

struct ExactResult {
  bool found = false;  // a complete schedule of fewer than `best` rounds; `rounds` holds it
  std::vector<std::vector<geometry::Cell>> rounds;
  // Distinct (P, layer) states of the layers checked: what --max-states bounds.
  std::uint64_t states = 0;
  verifier::Limit limit = verifier::Limit::None;  // what stopped it, when something did
};

// Breadth-first by round for a complete schedule of fewer than `best` rounds (best: the schedule
// in hand; SIZE_MAX when there is none). o's limits and threads bound the search; a limit, or the
// system refusing memory (reported as Limit::Memory), ends it with found = false.
ExactResult exactSchedule(const ScheduleProblem& e, const ScheduleOptions& o, std::size_t best);

}  // namespace cairn::planner::schedule
