#pragma once
// A rule set's own instantiation of the explicit search, with its site computation inlined into
// the model's per-state step (StructureModel<K, Rule>) instead of called through SiteKernel's
// virtual function once per state. On `row` over the 7 x 7 square that call, with the neighbour
// masks passed through memory, is about a third of the time a state spends in the model; whole
// searches gain much less, as the per-state step overlaps with the successor loop's stores.
//
// A mask rule set opts in from its own file, so that adding a rule set stays one file plus a
// registry line and nothing outside the rule set names it:
//
//   class MyRule final : public MaskRuleSet<MyRule>, public InlinedSearchOf<MyRule> { ... };
//
// The explorer asks for it before instantiating the search with the generic model; every rule
// set without it, and every width or search it does not cover (symmetry reduction, the other
// engines), takes the generic path. Each instantiation adds a layered search to the rule set's
// object file, so only a rule set whose per-state time matters should opt in.
//
// Contract: verifyInlined(k, ...) returns what the explorer's generic path returns for this rule
// set at key width k (the same Verification: counts, verdict, counterexample), or nullopt when
// the rule set carries no instantiation at width k. Thread safety as RuleSet's.

#include <cstddef>
#include <optional>

#include "geometry/ShapeMap.h"
#include "verifier/DesignMasks.h"
#include "verifier/Explorer.h"
#include "verifier/ModelVerification.h"
#include "verifier/SearchTypes.h"
#include "verifier/StructureModel.h"

namespace cairn::verifier {

class InlinedSearch {
 public:
  // \pre masks describe `design`, the design this rule set was made for; k is the key width the
  //      explorer chose for it (StructureModel<1>::keyWordsFor).
  virtual std::optional<Verification> verifyInlined(std::size_t k,
                                                    const geometry::ShapeMap& design,
                                                    const DesignMasks& masks,
                                                    const SearchOptions& options) const = 0;

 protected:
  ~InlinedSearch() = default;
};

// The instantiation for a final mask rule set Rule (verifier/rules/MaskRuleSet.h) without
// protocol state, at one word (up to 64 cells). Two words were instantiated too and dropped:
// on `row` over the 9 x 9 square that search took about 5 % more CPU than the generic one.
template <class Rule>
class InlinedSearchOf : public InlinedSearch {
 public:
  std::optional<Verification> verifyInlined(std::size_t k, const geometry::ShapeMap& design,
                                            const DesignMasks& masks,
                                            const SearchOptions& options) const final {
    const Rule& rule = static_cast<const Rule&>(*this);
    if (rule.protocolBytes() != 0) return std::nullopt;
    if (k != 1) return std::nullopt;
    return verifyModel(design, masks, rule, StructureModel<1, Rule>(masks, rule), options);
  }

 protected:
  ~InlinedSearchOf() = default;
};

}  // namespace cairn::verifier
