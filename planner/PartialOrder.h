#pragma once
// The partial order of a rule set on a design (the paper's conclusion): the
// pairs (a, b) such that a is attached before b in every order the rule set allows. It is read
// off the reachable states: a precedes b iff no reachable partial structure holds b but not a
// (and b is placed in some reachable one). "Every order" means every sequence of attachments the
// rule set permits from the marker, including prefixes that end in a dead end; for a correct
// rule set these are the prefixes of complete orders. The marker precedes every other cell.
//
// The reachable states are enumerated by the verifier's layered search (verifier/LayeredSearch.h,
// on the verifier's own state model with no property checked), so the enumeration has its
// threads, limits and compact layers; a listener (verifier/SearchListener.h) collects the
// structures per thread and merges them at each layer end. When a limit stops it (the state cap
// counts distinct partial structures, as verify's --max-states does) the result is
// `complete = false`: the pairs found are then only candidates (an unseen state could refute any
// of them).

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "verifier/RuleSet.h"
#include "verifier/SearchLimits.h"

namespace cairn::planner {

// The shared limits (verifier/SearchLimits.h): maxStates counts distinct (P, protocol) states
// (2 million unless set); memory, time and an interruption end the enumeration as incomplete.
struct PartialOrderOptions : verifier::SearchLimits {
  PartialOrderOptions() { maxStates = 2000000; }
  unsigned threads = 2;
};

struct PartialOrder {
  std::vector<geometry::Cell> cells;  // the design's cells, marker-relative, row-major
  // Indices into `cells`, sorted: the whole relation and its transitive reduction (the Hasse
  // diagram: a covers-edge for each pair with nothing in between).
  std::vector<std::pair<std::size_t, std::size_t>> precedes;
  std::vector<std::pair<std::size_t, std::size_t>> reduction;
  bool complete = true;         // every reachable state was enumerated
  std::uint64_t states = 0;     // distinct partial structures enumerated
  std::uint64_t protocolStates = 0;  // distinct (P, protocol) states (== states without protocol)
  std::size_t layers = 0;
};

// \pre rules was built for `design`. Throws std::length_error beyond the verifier's size.
PartialOrder computePartialOrder(const geometry::ShapeMap& design, const verifier::RuleSet& rules,
                                 const PartialOrderOptions& options = {});

// The transitive reduction (Boost Graph) of a DAG on `vertices` vertices: the edges not implied
// by others. \pre the edges form a DAG. Result sorted.
std::vector<std::pair<std::size_t, std::size_t>> transitiveReduction(
    std::size_t vertices, const std::vector<std::pair<std::size_t, std::size_t>>& edges);

// The layer of each vertex in a drawing: the length of the longest chain of reduction edges
// ending at it (sources are layer 0).
std::vector<std::size_t> longestChainLayers(
    std::size_t vertices, const std::vector<std::pair<std::size_t, std::size_t>>& edges);

}  // namespace cairn::planner
