#pragma once
// Listener hooks of the layered search (verifier/LayeredSearch.h), in the way DIVINE separates
// the search from what is computed along it: the search calls onState for every state it checks,
// on the thread that checks it, and onLayerEnd once per layer boundary on one thread, when every
// state of the layer has been checked and no thread runs. A listener keeps one accumulator per
// thread (start() says how many) and merges them in onLayerEnd, so that it needs no locks and
// its result does not depend on which thread checked which state.
//
// A layer that a limit cuts short gets onState calls for some of its states and no onLayerEnd:
// a listener that merges only at layer ends sees whole layers only.

#include <cstddef>
#include <span>

#include "verifier/Model.h"
#include "verifier/PartialStructure.h"

namespace cairn::verifier {

struct SearchStats;

class SearchListener {
 public:
  virtual ~SearchListener() = default;
  // Before the first state, with the number of threads (ids 0 .. threads - 1) that call onState.
  virtual void start(unsigned /*threads*/) {}
  // One state checked by thread `thread`: its key's words and what the model's expand() found.
  virtual void onState(unsigned thread, std::span<const Word> key, const StateCheck& check) = 0;
  // Every state of `layer` has been checked; `stats` counts the layers up to this one.
  virtual void onLayerEnd(std::size_t /*layer*/, const SearchStats& /*stats*/) {}
};

}  // namespace cairn::verifier
