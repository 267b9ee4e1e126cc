#include "verifier/rules/Physical.h"

#include "verifier/PromelaGuards.h"
#include "verifier/rules/MaskRuleSet.h"
#include "verifier/symbolic/SiteEncoding.h"

namespace cairn::verifier {
namespace {

class Physical final : public MaskRuleSet<Physical> {
 public:
  using MaskRuleSet::MaskRuleSet;

  template <std::size_t K>
  CellBits<K> sites(const CellBits<K>& p) const {
    return sites<K>(p, masks().neighbours(p));
  }
  // \pre n == masks().neighbours(p)
  template <std::size_t K>
  CellBits<K> sites(const CellBits<K>& p, const Neighbours<K>& n) const {
    return andNot(n.any(), p | n.opposite());
  }
  std::string ruleRefusal(const CellBits<kMaxWords>& p, std::size_t site) const {
    return blockedReason(p, site);
  }
};

// The circuit (verifier/symbolic/SiteEncoding.h): exactly SPEC §3's physical test.
void encodePhysical(symbolic::SiteEncoding& e) {
  e.attachable.assign(e.design.size(), symbolic::kFalse);
  for (std::size_t i = 0; i < e.design.size(); ++i) {
    e.poll(i);
    if (i != e.marker) e.attachable[i] = symbolic::physicalTest(e, i, symbolic::adjacentTest(e, i));
  }
}

// The Promela guard (verifier/PromelaGuards.h): adjacent and not blocked.
std::string promelaPhysical(const PromelaGuards& g, int i) {
  std::vector<PromelaExpr> terms = g.adjacentTerms(i);
  terms.push_back(notOf(g.blockedAt(i)));
  return allOf(terms).text;
}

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
  info.encodeAttachable = &encodePhysical;
  info.promelaAttachable = &promelaPhysical;
  info.symmetries = allSymmetries();  // opposite sides stay opposite under every symmetry
  return info;
}

}  // namespace cairn::verifier
