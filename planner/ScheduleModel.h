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
// A node first reached in fewer rounds is not expanded again when a later layer reaches it, and
// the schedule returned among the shortest is the one of the breadth-first loop this model
// replaced (the first complete node in its discovery order: layer by layer, each node's
// successors in the enumeration's order). The model settles that order as the search goes:
// each node's first layer and its discovery rank there, fixed at each layer end (through its
// own search listener, when no thread runs, so that nothing depends on the threads' timing). The
// complete structure has one key per layer, and once it is found the model's transitions are
// those of the discovery tree only, so the walk-back follows each node's first discoverer. The
// state budget counts, as that loop did, the rounds generated until the complete node.
//
// What the model keeps beside the layered search's own memory (one entry per node met, like the
// loop's `seen` set, the discoveries of the layer being expanded, the protocol-state sets) asks
// the layered search's budget before it grows, so maxMemoryBytes bounds it with the search's pool:
// a refusal ends the search with Limit::Memory.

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
  // Rounds generated, counted as the old loop counted them (to the first complete node; the
  // budget + 1 when the budget stopped it): what maxStates bounds.
  std::uint64_t states = 0;
  verifier::Limit limit = verifier::Limit::None;  // what stopped it, when something did
  // What the search counted against maxMemoryBytes at its end: the layered search's pool and
  // scratch, and the model's tables.
  std::uint64_t memoryBytes = 0;
};

// Breadth-first by round for a complete schedule of fewer than `best` rounds (best: the schedule
// in hand; SIZE_MAX when there is none). o's limits and threads bound the search; a limit, or the
// system refusing memory (reported as Limit::Memory), ends it with found = false. When each is
// noticed: o.cancel, an interruption and the time limit where the layered search polls its clock
// (every few pieces of a layer's expansion, every bucket of a merge: a bucket's successors fit in
// the L2 cache, so well under a millisecond), and o.cancel and an interruption also every 64
// rounds of one state's enumeration; maxMemoryBytes before the model's tables or the
// search's pool grow; maxStates at each layer end (the count is the old loop's, which depends on
// every state of the layer), but once the states expanded so far have passed it the layer keeps
// only a complete successor, so the memory stays near what the budget's successors take; the
// layer's rounds are still enumerated to the end (that time is not bounded by the budget), its
// successors merged and then checked as dead ends, which ends the search.
ExactResult exactSchedule(const ScheduleProblem& e, const ScheduleOptions& o, std::size_t best);

}  // namespace cairn::planner::schedule
