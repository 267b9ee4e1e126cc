#include "verifier/rules/Row.h"

#include "verifier/rules/MaskRuleSet.h"

namespace cairn::verifier {
namespace {

using geometry::Cell;
using geometry::Direction;

class Row final : public MaskRuleSet<Row> {
 public:
  using MaskRuleSet::MaskRuleSet;

  template <std::size_t K>
  CellBits<K> sites(const CellBits<K>& p) const {
    const DesignMasks& m = masks();
    const Neighbours<K> n = m.neighbours(p);
    const CellBits<K> vertical = n.vertical(), horizontal = n.horizontal();
    const CellBits<K> open = andNot(vertical | horizontal, p | n.opposite());
    // Only vertical neighbours: each of them needs the row empty; only horizontal ones: the
    // column. A site with both has c±(1,0) and c±(0,1) in P, so every neighbour agrees.
    const CellBits<K> needRow = andNot(vertical, horizontal);
    const CellBits<K> needColumn = andNot(horizontal, vertical);
    return andNot(open, (needRow & m.rowsHit(p)) | (needColumn & m.columnsHit(p)));
  }

  std::string ruleRefusal(const CellBits<kMaxWords>& p, std::size_t site) const {
    if (auto reason = blockedReason(p, site); !reason.empty()) return reason;
    const Cell c = design().cells()[site];
    auto has = [&](Cell n) {
      const int i = design().indexOf(n);
      return i >= 0 && p.test(static_cast<std::size_t>(i));
    };
    const bool horizontal =
        has(neighbour(c, Direction::East)) || has(neighbour(c, Direction::West));
    const bool vertical =
        has(neighbour(c, Direction::North)) || has(neighbour(c, Direction::South));
    // The refusing neighbour and the line (row or column) it protects.
    const bool rowCase = vertical && !horizontal;
    const Direction face =
        rowCase ? (has(neighbour(c, Direction::North)) ? Direction::North : Direction::South)
                : (has(neighbour(c, Direction::East)) ? Direction::East : Direction::West);
    const CellSetView line = rowCase ? masks().rowOf(site) : masks().columnOf(site);
    // The block of that line nearest to the site names the separation.
    std::size_t nearest = site;
    int best = -1;
    for (std::size_t i = 0; i < design().size(); ++i) {
      if (!line.test(i) || !p.test(i)) continue;
      const Cell o = design().cells()[i];
      const int d = std::abs(o.x - c.x) + std::abs(o.y - c.y);
      if (best < 0 || d < best) best = d, nearest = i;
    }
    if (best < 0) return {};  // not refused by this rule (cannot happen for a refused site)
    const Cell n = neighbour(c, face);
    const std::string sides = rowCase
                                  ? geometry::toString(neighbour(c, Direction::West)) + " nor " +
                                        geometry::toString(neighbour(c, Direction::East))
                                  : geometry::toString(neighbour(c, Direction::South)) + " nor " +
                                        geometry::toString(neighbour(c, Direction::North));
    return "the block at " + geometry::toString(n) + " (" + std::string(geometry::toString(face)) +
           " of " + geometry::toString(c) + ") disagrees: the " + (rowCase ? "row" : "column") +
           " of " + geometry::toString(c) + " already holds a block at " + cellName(nearest) +
           " and neither " + sides +
           " holds one, so the new block would be separated from it (Fig. 2B)";
  }
};

}  // namespace

RuleSetInfo rowRuleSet() {
  return {"row", "physical, and no second separated block in a row or column (whole-row knowledge)",
          "Section IV, the gap rule of Fig. 2B as Alg 2 states it (criteria 1 and 2)",
          [](const geometry::ShapeMap& design, std::string_view) -> std::unique_ptr<RuleSet> {
            return std::make_unique<Row>(design);
          }};
}

}  // namespace cairn::verifier
