#pragma once
// A light driver of the same model (verifier/StructureModel.h) for small state spaces, where
// `cairn sweep` verifies hundreds of thousands of designs of a dozen cells each: one thread, each
// layer a sorted run of keys in one buffer per thread, no memory pool, no buckets, no compression. Set-up is a few
// allocations instead of the layered search's thread team, 4 KB blocks, filters and per-layer
// histograms, which cost more than the whole search of a 12-cell design (bench/RESULTS.md,
// "Sweep").
//
// Same contract as verifier::explore() (verifier/Explorer.h), to the bit: the same states,
// protocol states, transitions, violation counts and layer sizes, the same verdict, and the same
// counterexample (the least violating key of the first violating layer, walked back through the
// first candidate predecessor in the model's order that leads to it), because it drives the same
// model and follows the same conventions; tests/test_sweep.cpp compares the two. It keeps every
// layer in memory uncompressed (and each thread keeps its buffers' capacity for the next call),
// so it is for state spaces of up to a few million keys; limits are
// checked between layers (verifier/search/LimitGuard.h: states, the clock and an interruption or
// cancel, memory), and progress is reported between layers. The listener is called as the layered
// search calls it, from one thread (start(1), every state, every layer end). threads, pool and
// successorBudgetBytes tune the layered search's machinery, which this driver does not have: they
// do not apply.

#include <string_view>

#include "geometry/ShapeMap.h"
#include "verifier/Explorer.h"
#include "verifier/RuleSet.h"
#include "verifier/SearchTypes.h"

namespace cairn::verifier {

// \pre rules was made by a RuleSetInfo for this very design (same marker).
// Throws std::length_error as explore() does.
Verification exploreCompact(const geometry::ShapeMap& design, const RuleSet& rules,
                            std::string_view rulesName, const SearchOptions& options);

}  // namespace cairn::verifier
