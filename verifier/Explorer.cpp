#include "verifier/Explorer.h"

#include <algorithm>
#include <stdexcept>

#include "geometry/EnumNames.h"
#include "verifier/DesignMasks.h"
#include "verifier/LayeredSearch.h"
#include "verifier/StructureModel.h"

namespace cairn::verifier {

std::string_view toString(Verdict v) {
  static constexpr geometry::EnumNames<Verdict, 3> kNames(
      {"correct", "counterexample", "incomplete"});
  return kNames[v];
}

namespace {

template <std::size_t K>
Verification run(const geometry::ShapeMap& design, const DesignMasks& masks, const RuleSet& rules,
                 const SearchOptions& options) {
  using Model = StructureModel<K>;
  const Model model(masks, rules);
  LayeredSearch<Model> search(model, options);
  Verification v;
  v.protocol = rules.protocolBytes() != 0;
  v.stats = search.run();
  const auto& path = search.path();
  if (!path.empty()) {
    v.verdict = Verdict::Counterexample;
    Counterexample cx;
    cx.kind = primaryViolation(v.stats.counterexampleViolations);
    for (std::size_t i = 1; i < path.size(); ++i) {
      const auto before = model.structure(path[i - 1]), after = model.structure(path[i]);
      cx.trace.push_back(design.cells()[andNot(after, before).first()]);
    }
    const auto& last = path.back();
    cx.structure = cellsOf(design, model.view(last));
    std::vector<Word> attachable(masks.words());
    rules.attachable(model.view(last), model.protocol(last), CellSetRef{attachable});
    const bool any = std::any_of(attachable.begin(), attachable.end(), [](Word w) { return w; });
    cx.violations = violationsOf(design, masks, model.view(last), any);
    std::stable_partition(cx.violations.begin(), cx.violations.end(),
                          [&](const Violation& x) { return x.kind == cx.kind; });
    if (cx.violations.empty() || cx.violations.front().kind != cx.kind)
      throw std::logic_error("cairn internal error: counterexample state does not violate " +
                             std::string(toString(cx.kind)));
    v.counterexample = std::move(cx);
  } else {
    v.verdict = v.stats.limit == Limit::None ? Verdict::Correct : Verdict::Incomplete;
  }
  return v;
}

Verification runWithKeyWidth(std::size_t k, const geometry::ShapeMap& design,
                             const DesignMasks& masks, const RuleSet& rules,
                             const SearchOptions& options) {
  Verification v;
  switch (k) {
    case 1:
      v = run<1>(design, masks, rules, options);
      break;
    case 2:
      v = run<2>(design, masks, rules, options);
      break;
    case 4:
      v = run<4>(design, masks, rules, options);
      break;
    case 8:
      v = run<8>(design, masks, rules, options);
      break;
    case 16:
      v = run<16>(design, masks, rules, options);
      break;
    case 32:
      v = run<32>(design, masks, rules, options);
      break;
    case 64:
      v = run<64>(design, masks, rules, options);
      break;
    default:
      throw std::length_error("the rule set's protocol state (" +
                              std::to_string(rules.protocolBytes()) + " bytes) on a design of " +
                              std::to_string(design.size()) +
                              " cells needs keys wider than the verifier's 512 bytes");
  }
  return v;
}

}  // namespace

Verification explore(const geometry::ShapeMap& design, const RuleSet& rules,
                     std::string_view rulesName, const SearchOptions& options) {
  const DesignMasks masks(design);
  const std::size_t k = StructureModel<1>::keyWordsFor(design.size(), rules.protocolBytes());
  Verification v;
  try {
    v = runWithKeyWidth(k, design, masks, rules, options);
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

}  // namespace cairn::verifier
