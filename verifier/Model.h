#pragma once
// What the layered search engine (verifier/LayeredSearch.h) explores: a "model", a compile-time
// interface in the style of DIVINE's successor generators. The engine knows nothing about blocks,
// rules or robots; a model knows nothing about layers, threads or memory.
//
// A model M provides
//
//   static constexpr std::size_t kKeyWords;        // K: a state is std::array<Word, K>
//   using Key = std::array<Word, kKeyWords>;
//   std::size_t structureWords() const;            // W <= K: the leading words that project the
//                                                  // state to its partial structure P
//   Key initial() const;
//   // Checks the properties of `s` and, when `successors` is true, calls emit(const Key&) once
//   // per outgoing transition (duplicates allowed; the engine removes them).
//   template <class Emit> StateCheck expand(const Key& s, bool successors, Emit&& emit) const;
//   // Calls f(const Key& c) -> bool for the projections of possible predecessors of s, in a
//   // fixed order, until f returns true; only the first structureWords() words of c are read.
//   template <class F> void predecessors(const Key& s, F&& f) const;
//   // Optional, under symmetry reduction: the size of the orbit of s's projection.
//   std::uint64_t structureOrbit(const Key& s) const;
//   // Optional, for a model whose successors each set one more bit of the state: the engine
//   // then runs the successor loop itself, from the site set, where successorsBySite() is true
//   // (checked once per search), and calls expand() otherwise.
//   bool successorsBySite() const;
//   // \pre successorsBySite(). The StateCheck of expand(s, true, emit), and in `sites` the bits
//   // (disjoint from s, zero outside the first structureWords() words) whose every one, set in
//   // s, gives one successor: the successors expand() would emit, one per bit, no others.
//   StateCheck expandSites(const Key& s, Key& sites) const;
//
// Contract the engine relies on:
// - every transition leads from layer k to layer k + 1 (for the structure models: it attaches
//   one block, so the layer of a state is |P| - 1 and the state graph is a DAG). A model whose
//   steps do not all advance (robots walking) must fold them into advancing macro-steps,
//   so that the layer is still a function of the state;
// - a key never is all zeros (the engine uses that as its empty slot): the marker's bit is set
//   in every projection;
// - unused padding words and bytes of a key are zero, so equal states have equal keys;
// - expand(s)'s checks and successors are a function of s alone: the walk-back calls it again on
//   stored keys, and re-derives a layer that is not kept (SearchOptions::storedLayerGap) by
//   expanding the kept layer before it. A model whose successors depend on what it has seen so
//   far must have every layer kept (storedLayerGap = 1);
// - all functions are const and safe to call from several threads at once.

#include <cstdint>

#include "verifier/PartialStructure.h"
#include "verifier/Property.h"

namespace cairn::verifier {

// What expand() found out about one state.
struct StateCheck {
  std::uint32_t transitions = 0;  // outgoing transitions (attachable sites)
  std::uint8_t violations = 0;    // bitOf(Property) for each property the state violates
  // The states this one stands for: 1, or under symmetry reduction the size of its orbit
  // (verifier/SymmetricModel.h). The engine weights its orbit counts (SearchStats::orbits) by it.
  std::uint32_t orbit = 1;
};

}  // namespace cairn::verifier
