#include "verifier/rules/Adjacent.h"

#include "verifier/rules/MaskRuleSet.h"

namespace cairn::verifier {
namespace {

class Adjacent final : public MaskRuleSet<Adjacent> {
 public:
  using MaskRuleSet::MaskRuleSet;

  template <std::size_t K>
  CellBits<K> sites(const CellBits<K>& p) const {
    return andNot(masks().adjacentTo(p), p);
  }
  // Every adjacent site is attachable, so this is never asked.
  std::string ruleRefusal(const CellBits<kMaxWords>&, std::size_t) const { return {}; }
};

}  // namespace

RuleSetInfo adjacentRuleSet() {
  RuleSetInfo info{
      "adjacent", "any empty design site next to the structure (the naive baseline)",
      "Section III (attachment next to existing blocks), without the constraints of Fig. 2",
      [](const geometry::ShapeMap& design, std::string_view) -> std::unique_ptr<RuleSet> {
        return std::make_unique<Adjacent>(design);
      }};
  // The naive baseline: it ignores the physical constraint, so most designs have blocked sites.
  info.baseline = true;
  return info;
}

}  // namespace cairn::verifier
