#pragma once
// One explicit search of a structure model (verifier/StructureModel.h), from the initial state to
// the verdict: the layered search over the model, and the counterexample of the path it found.
// The explorer (verifier/Explorer.cpp) runs it with the generic model, and a rule set that
// instantiates its own search (verifier/InlinedSearch.h) with a model specialised to it: one
// definition, so both give the same Verification for the same model behaviour.

#include "geometry/ShapeMap.h"
#include "verifier/CounterexampleOf.h"
#include "verifier/DesignMasks.h"
#include "verifier/Explorer.h"
#include "verifier/LayeredSearch.h"
#include "verifier/RuleSet.h"

namespace cairn::verifier {

// \pre model was built from `masks` and `rules`, which describe `design`.
template <class Model>
Verification verifyModel(const geometry::ShapeMap& design, const DesignMasks& masks,
                         const RuleSet& rules, const Model& model, const SearchOptions& options) {
  LayeredSearch<Model> search(model, options);
  Verification v;
  v.protocol = rules.protocolBytes() != 0;
  v.stats = search.run();
  const auto& path = search.path();
  if (!path.empty()) {
    v.verdict = Verdict::Counterexample;
    v.counterexample =
        counterexampleOf(design, masks, rules, model, path, v.stats.counterexampleViolations);
  } else {
    v.verdict = v.stats.limit == Limit::None ? Verdict::Correct : Verdict::Incomplete;
  }
  return v;
}

}  // namespace cairn::verifier
