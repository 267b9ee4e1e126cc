#include "verifier/Explorer.h"

#include <algorithm>
#include <optional>
#include <utility>
#include <stdexcept>

#include "geometry/EnumNames.h"
#include "verifier/CounterexampleOf.h"
#include "verifier/DesignMasks.h"
#include "verifier/InlinedSearch.h"
#include "verifier/LayeredSearch.h"
#include "verifier/ModelVerification.h"
#include "verifier/StructureModel.h"
#include "verifier/SymmetricModel.h"
#include "verifier/search/KeyWidth.h"

namespace cairn::verifier {

std::string_view toString(Verdict v) {
  static constexpr geometry::EnumNames<Verdict, 3> kNames(
      {"correct", "counterexample", "incomplete"});
  return kNames[v];
}

namespace {

// Real states along a path of canonical ones: path[i] is the image of real[i] under some group
// element h_i. Each step of the canonical path attaches a site s to path[i - 1] and maps the
// result to path[i] by g; the real step attaches h_{i-1}^-1(s) to real[i - 1], and h_i = g h_{i-1}.
// Every real step is taken through the plain model, so a rule set that were not invariant under
// the group would show here as a step it does not permit.
template <std::size_t K>
std::vector<typename StructureModel<K>::Key> realPath(
    const SymmetricModel<K>& model, const DesignSymmetry& symmetry,
    const std::vector<typename StructureModel<K>::Key>& path) {
  using Key = typename StructureModel<K>::Key;
  const auto fail = [] {
    throw std::logic_error(
        "cairn internal error: the symmetry-reduced counterexample does not expand to a real "
        "trace (is the rule set invariant under the design's symmetries?)");
  };
  const auto& base = model.base();
  std::vector<Key> real = {base.initial()};
  std::size_t h = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    std::optional<std::pair<std::size_t, std::size_t>> step;  // site, g
    base.expand(path[i - 1], true, [&](const Key& n) {
      if (step) return;
      const auto [c, g] = model.canonical(n);
      if (!SymmetricModel<K>::keyEqual(c, path[i])) return;
      step = {andNot(base.structure(n), base.structure(path[i - 1])).first(), g};
    });
    if (!step) fail();
    const std::uint32_t site = symmetry.cellImage[symmetry.inverse[h]][step->first];
    std::optional<Key> next;
    base.expand(real.back(), true, [&](const Key& n) {
      if (base.structure(n).test(site) && !base.structure(real.back()).test(site)) next = n;
    });
    if (!next) fail();
    real.push_back(*next);
    h = symmetry.compose[step->second][h];
    if (!SymmetricModel<K>::keyEqual(model.image(h, real.back()), path[i])) fail();
  }
  return real;
}

template <std::size_t K>
Verification runSymmetric(const geometry::ShapeMap& design, const DesignMasks& masks,
                          const RuleSet& rules, const SearchOptions& options,
                          const DesignSymmetry& symmetry) {
  using Model = SymmetricModel<K>;
  const Model model(masks, rules, symmetry);
  LayeredSearch<Model> search(model, options);
  Verification v;
  v.protocol = rules.protocolBytes() != 0;
  const SearchStats explored = search.run();
  // The document's counts are what the unreduced search counts; what was explored goes beside.
  v.stats = explored;
  v.stats.states = explored.orbits.states;
  v.stats.protocolStates = explored.orbits.protocolStates;
  v.stats.transitions = explored.orbits.transitions;
  v.stats.violations = explored.orbits.violations;
  v.stats.layerStates = explored.orbits.layerStates;
  SymmetryReduction r;
  r.group = symmetry.group;
  r.generators = symmetry.generators;
  r.states = explored.states;
  r.protocolStates = explored.protocolStates;
  r.transitions = explored.transitions;
  r.violations = explored.violations;
  r.layerStates = explored.layerStates;
  v.symmetry = std::move(r);
  const auto& path = search.path();
  if (!path.empty()) {
    v.verdict = Verdict::Counterexample;
    v.counterexample = counterexampleOf(design, masks, rules, model.base(),
                                        realPath(model, symmetry, path),
                                        v.stats.counterexampleViolations);
  } else {
    v.verdict = v.stats.limit == Limit::None ? Verdict::Correct : Verdict::Incomplete;
  }
  return v;
}

Verification runWithKeyWidth(std::size_t k, const geometry::ShapeMap& design,
                             const DesignMasks& masks, const RuleSet& rules,
                             const SearchOptions& options, const DesignSymmetry* symmetry) {
  if (const auto* inlined = dynamic_cast<const InlinedSearch*>(&rules); inlined && !symmetry)
    if (std::optional<Verification> v = inlined->verifyInlined(k, design, masks, options))
      return std::move(*v);
  return search::withKeyWidth(k, rules.protocolBytes(), design.size(), [&](auto width) {
    constexpr std::size_t K = decltype(width)::value;
    return symmetry ? runSymmetric<K>(design, masks, rules, options, *symmetry)
                    : verifyModel(design, masks, rules, StructureModel<K>(masks, rules), options);
  });
}

}  // namespace

namespace {

Verification exploreWith(const geometry::ShapeMap& design, const RuleSet& rules,
                         std::string_view rulesName, const SearchOptions& options,
                         const DesignSymmetry* symmetry) {
  const DesignMasks masks(design);
  const std::size_t k = StructureModel<1>::keyWordsFor(design.size(), rules.protocolBytes());
  Verification v;
  try {
    v = runWithKeyWidth(k, design, masks, rules, options, symmetry);
  } catch (const std::bad_alloc&) {
    // Memory the engine does not account for ran out (the system refused it before the limit):
    // an answer still, incomplete for memory, with nothing counted that could mislead.
    v = Verification{};
    v.protocol = rules.protocolBytes() != 0;
    v.stats.limit = Limit::Memory;
  }
  v.rules = std::string(rulesName);
  return v;
}

}  // namespace

Verification explore(const geometry::ShapeMap& design, const RuleSet& rules,
                     std::string_view rulesName, const SearchOptions& options) {
  return exploreWith(design, rules, rulesName, options, nullptr);
}

Verification exploreSymmetric(const geometry::ShapeMap& design, const RuleSet& rules,
                              std::string_view rulesName, const SearchOptions& options,
                              const DesignSymmetry& symmetry) {
  if (symmetry.cellImage.empty() || symmetry.cellImage.front().size() != design.size())
    throw std::logic_error("exploreSymmetric: the symmetry was computed for another design");
  return exploreWith(design, rules, rulesName, options, &symmetry);
}

}  // namespace cairn::verifier
