#include "verifier/Violation.h"

namespace cairn::verifier {

using geometry::Cell;
using geometry::Direction;

std::vector<Cell> cellsOf(const geometry::ShapeMap& design, CellSetView set) {
  std::vector<Cell> out;
  for (std::size_t i = 0; i < design.size(); ++i)
    if (set.test(i)) out.push_back(design.cells()[i]);
  return out;
}

std::vector<Violation> violationsOf(const geometry::ShapeMap& design, const DesignMasks& masks,
                                    CellSetView p, bool anyAttachable) {
  CellBits<kMaxWords> bits;
  for (std::size_t i = 0; i < masks.words(); ++i) bits.w[i] = p.words[i];
  const CellBits<kMaxWords> free = andNot(masks.all<kMaxWords>(), bits);
  std::vector<Violation> out;
  for (Property kind : kProperties) {
    Violation v{kind, {}};
    switch (kind) {
      case Property::DeadEnd:
        if (anyAttachable || free.none()) continue;
        v.cells = cellsOf(design, free.view());
        break;
      case Property::Blocked: {
        const CellBits<kMaxWords> blocked = masks.blockedSites(bits);
        if (blocked.none()) continue;
        const std::size_t site = blocked.first();
        const Cell c = design.cells()[site];
        v.cells.push_back(c);
        auto has = [&](Cell n) {
          const int i = design.indexOf(n);
          return i >= 0 && bits.test(static_cast<std::size_t>(i));
        };
        const bool horizontal =
            has(neighbour(c, Direction::West)) && has(neighbour(c, Direction::East));
        v.cells.push_back(neighbour(c, horizontal ? Direction::West : Direction::South));
        v.cells.push_back(neighbour(c, horizontal ? Direction::East : Direction::North));
        break;
      }
      case Property::Trapped: {
        const CellBits<kMaxWords> trapped = masks.unreachable(bits);
        if (trapped.none()) continue;
        v.cells = cellsOf(design, trapped.view());
        break;
      }
    }
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace cairn::verifier
