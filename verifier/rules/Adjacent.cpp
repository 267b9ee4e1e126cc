#include "verifier/rules/Adjacent.h"

#include "verifier/PromelaGuards.h"
#include "verifier/rules/MaskRuleSet.h"
#include "verifier/symbolic/SiteEncoding.h"

namespace cairn::verifier {
namespace {

class Adjacent final : public MaskRuleSet<Adjacent> {
 public:
  using MaskRuleSet::MaskRuleSet;

  template <std::size_t K>
  CellBits<K> sites(const CellBits<K>& p) const {
    return andNot(masks().adjacentTo(p), p);
  }
  // \pre n == masks().neighbours(p) (so n.any() == masks().adjacentTo(p))
  template <std::size_t K>
  CellBits<K> sites(const CellBits<K>& p, const Neighbours<K>& n) const {
    return andNot(n.any(), p);
  }
  // Every adjacent site is attachable, so this is never asked.
  std::string ruleRefusal(const CellBits<kMaxWords>&, std::size_t) const { return {}; }
};

// The circuit (verifier/symbolic/SiteEncoding.h): exactly SPEC §3's adjacency test.
void encodeAdjacent(symbolic::SiteEncoding& e) {
  e.attachable.assign(e.design.size(), symbolic::kFalse);
  for (std::size_t i = 0; i < e.design.size(); ++i) {
    e.poll(i);
    if (i != e.marker) e.attachable[i] = symbolic::adjacentTest(e, i).adjacent;
  }
}

// The Promela guard (verifier/PromelaGuards.h): SPEC §3's adjacency, nothing else.
std::string promelaAdjacent(const PromelaGuards& g, int i) {
  return allOf(g.adjacentTerms(i)).text;
}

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
  info.encodeAttachable = &encodeAdjacent;
  info.promelaAttachable = &promelaAdjacent;
  info.symmetries = allSymmetries();  // the test treats every direction alike
  return info;
}

}  // namespace cairn::verifier
