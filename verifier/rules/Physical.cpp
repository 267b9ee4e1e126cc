#include "verifier/rules/Physical.h"

#include "verifier/rules/MaskRuleSet.h"

namespace cairn::verifier {
namespace {

class Physical final : public MaskRuleSet<Physical> {
 public:
  using MaskRuleSet::MaskRuleSet;

  template <std::size_t K>
  CellBits<K> sites(const CellBits<K>& p) const {
    const Neighbours<K> n = masks().neighbours(p);
    return andNot(n.any(), p | n.opposite());
  }
  std::string ruleRefusal(const CellBits<kMaxWords>& p, std::size_t site) const {
    return blockedReason(p, site);
  }
};

}  // namespace

RuleSetInfo physicalRuleSet() {
  RuleSetInfo info{
      "physical", "adjacent and not between two blocks on opposite sides",
      "Section III, the physical constraint of Fig. 2A",
      [](const geometry::ShapeMap& design, std::string_view) -> std::unique_ptr<RuleSet> {
        return std::make_unique<Physical>(design);
      }};
  // The physical constraint alone is unsafe (Fig. 2B: it can leave a site that fills last
  // trapped): a baseline for what the row rules add.
  info.baseline = true;
  return info;
}

}  // namespace cairn::verifier
