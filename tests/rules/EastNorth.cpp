#include "tests/rules/EastNorth.h"

#include <memory>
#include <string>
#include <vector>

#include "verifier/PromelaGuards.h"
#include "verifier/rules/MaskRuleSet.h"
#include "verifier/symbolic/SiteEncoding.h"

namespace cairn::test {
namespace {

using geometry::Direction;
using verifier::CellBits;

class EastNorth final : public verifier::MaskRuleSet<EastNorth> {
 public:
  using MaskRuleSet::MaskRuleSet;

  template <std::size_t K>
  CellBits<K> sites(const CellBits<K>& p) const {
    const verifier::Neighbours<K> n = masks().neighbours(p);
    return andNot(n.west | n.south, p | n.opposite());
  }
  std::string ruleRefusal(const CellBits<verifier::kMaxWords>& p, std::size_t site) const {
    const std::string blocked = blockedReason(p, site);
    return blocked.empty() ? cellName(site) + " has no block to its west or south" : blocked;
  }
};

// The circuit, exact: empty, a block west or south, not blocked.
void encode(verifier::symbolic::SiteEncoding& e) {
  using namespace verifier::symbolic;
  Aig& g = e.aig;
  e.attachable.assign(e.design.size(), kFalse);
  for (std::size_t i = 0; i < e.design.size(); ++i) {
    e.poll(i);
    if (i == e.marker) continue;
    const Lit from = g.orOf(e.blockAt(i, Direction::West), e.blockAt(i, Direction::South));
    const Lit opposite =
        g.orOf(g.andOf(e.blockAt(i, Direction::East), e.blockAt(i, Direction::West)),
               g.andOf(e.blockAt(i, Direction::North), e.blockAt(i, Direction::South)));
    e.attachable[i] = g.andOf(negate(e.block[i]), g.andOf(from, negate(opposite)));
  }
}

// The Promela guard, from the rule's wording above.
std::string promela(const verifier::PromelaGuards& g, int i) {
  using verifier::allOf, verifier::anyOf, verifier::notOf;
  return allOf({notOf(g.cell(i)),
                anyOf({g.neighbourOf(i, Direction::West), g.neighbourOf(i, Direction::South)}),
                notOf(g.blockedAt(i))})
      .text;
}

}  // namespace

verifier::RuleSetInfo eastNorthRuleSet() {
  return {.name = "east-north",
          .description = "a test-only rule set: attach east or north of a block, never between two",
          .source = "none (tests/rules/EastNorth.h)",
          .make = [](const geometry::ShapeMap& design, std::string_view)
              -> std::unique_ptr<verifier::RuleSet> { return std::make_unique<EastNorth>(design); },
          .encodeAttachable = &encode,
          .promelaAttachable = &promela};
}

}  // namespace cairn::test
