#pragma once
// Options and outcome of the layered search (verifier/LayeredSearch.h), free of any model type so
// that the facade, the reports and the CLI can use them without instantiating the engine.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "verifier/SearchLimits.h"

namespace cairn::verifier {

class BlockPool;
class SearchListener;

// The layered search's options: the shared limits (maxStates counts distinct projections,
// maxMemoryBytes the engine's arenas and scratch) and its own.
struct SearchOptions : SearchLimits {
  // Keep expanding after the first layer with a violation, to the end of the state space
  // (every reachable state is expanded, violating or not), so that the counts are totals.
  bool exploreAll = false;
  unsigned threads = 2;
  // Successor bytes written before they are merged into the next layer mid-expansion; 0 means
  // twice the layer being expanded, at least 32 MB. (Tests set it tiny to exercise merging.)
  std::uint64_t successorBudgetBytes = 0;
  // Memory to draw from; the search makes its own when null. Passing one pool to successive
  // searches (--all-markers) reuses pages already touched.
  BlockPool* pool = nullptr;
  // Earlier layers kept (compressed) for the counterexample walk-back: layer 0 and every
  // storedLayerGap-th one after it. The walk-back re-derives a layer that is not kept from the
  // one before it, by expanding that layer's keys again, so a gap above 1 needs a model whose
  // successors are a function of the key alone (verifier/Model.h); 1 keeps every layer. Each
  // layer more in a gap multiplies the walk-back's work by about a structure's cell count.
  std::uint32_t storedLayerGap = 2;
  // Called for every state checked and at every layer end (verifier/SearchListener.h); not owned.
  SearchListener* listener = nullptr;
};

// Counts and verdict material of one search; keys of the counterexample path come separately,
// typed by the model.
struct SearchStats {
  std::uint64_t states = 0;                   // distinct projections (P) in the layers checked
  std::uint64_t protocolStates = 0;           // distinct keys in the layers checked
  std::uint64_t transitions = 0;              // outgoing transitions of the states checked
  std::array<std::uint64_t, 3> violations{};  // states violating each Property, by index
  std::vector<std::uint64_t> layerStates;     // distinct projections per layer checked
  std::size_t layers = 0;                     // layers checked completely
  Limit limit = Limit::None;
  std::size_t limitLayer = 0;  // the layer the limit stopped (not counted in the figures)
  std::uint8_t counterexampleViolations = 0;  // violation mask of the counterexample state
  std::size_t counterexampleLayer = 0;
  // What the states checked stand for: each counted with the size of its orbit under the
  // model's symmetry reduction (verifier/SymmetricModel.h), so that these are the counts the
  // unreduced search gives; equal to the counts above for a model without reduction. Filled by
  // the layered search (verifier/LayeredSearch.h).
  struct Orbits {
    std::uint64_t states = 0, protocolStates = 0, transitions = 0;
    std::array<std::uint64_t, 3> violations{};
    std::vector<std::uint64_t> layerStates;
  };
  Orbits orbits;
  std::uint64_t peakMemoryBytes = 0;
  // Bytes of the compressed earlier layers kept for counterexamples (their share of the memory).
  std::uint64_t storedLayerBytes = 0;
  double seconds = 0;
};

}  // namespace cairn::verifier
