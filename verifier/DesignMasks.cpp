#include "verifier/DesignMasks.h"

#include <map>
#include <utility>
#include <string>

namespace cairn::verifier {

using geometry::Cell;
using geometry::Direction;

std::size_t paddedWordsFor(std::size_t cells) {
  if (cells > kMaxVerifierCells)
    throw std::length_error("the design has " + std::to_string(cells) +
                            " cells; the exhaustive verifier handles at most " +
                            std::to_string(kMaxVerifierCells));
  const std::size_t w = wordsFor(cells);
  return w <= 3 ? w : w <= 4 ? 4 : 8;
}

namespace {

void setBit(DesignMasks::Mask& m, std::size_t i) { m[i >> 6] |= Word{1} << (i & 63); }

}  // namespace

DesignMasks::DesignMasks(const geometry::ShapeMap& design)
    : cells_(design.size()), words_(paddedWordsFor(design.size())) {
  if (design.empty()) throw std::invalid_argument("the design has no cells");
  const auto& cells = design.cells();
  const int markerIdx = design.indexOf({0, 0});
  if (markerIdx < 0) throw std::invalid_argument("the design does not contain its marker");
  marker_ = static_cast<std::size_t>(markerIdx);
  for (std::size_t i = 0; i < cells_; ++i) setBit(all_, i);

  // East and west neighbours are always the next and previous index; north and south need one
  // group per distinct index offset.
  std::map<std::size_t, Mask> north, south;
  for (std::size_t i = 0; i < cells_; ++i) {
    if (design.contains(neighbour(cells[i], Direction::East))) setBit(east_, i);
    if (design.contains(neighbour(cells[i], Direction::West))) setBit(west_, i);
    const int n = design.indexOf(neighbour(cells[i], Direction::North));
    if (n >= 0) setBit(north[static_cast<std::size_t>(n) - i], i);
    const int s = design.indexOf(neighbour(cells[i], Direction::South));
    if (s >= 0) setBit(south[i - static_cast<std::size_t>(s)], i);
  }
  // Diagonals: only for eulerCharacteristic(), whose corner-sharing pairs count whether or not
  // the cells between them are design cells.
  std::map<std::size_t, Mask> northEast, northWest;
  const auto step = [](Cell c, Direction a, Direction b) { return neighbour(neighbour(c, a), b); };
  for (std::size_t i = 0; i < cells_; ++i) {
    const int ne = design.indexOf(step(cells[i], Direction::North, Direction::East));
    if (ne >= 0) setBit(northEast[static_cast<std::size_t>(ne) - i], i);
    const int nw = design.indexOf(step(cells[i], Direction::North, Direction::West));
    if (nw >= 0) setBit(northWest[static_cast<std::size_t>(nw) - i], i);
    const auto in = [&](Direction a) { return design.contains(neighbour(cells[i], a)); };
    if (in(Direction::East) && in(Direction::North) && ne >= 0) setBit(fullWindows_, i);
    const std::array<std::pair<Direction, Direction>, 4> corners = {
        std::pair{Direction::East, Direction::North}, std::pair{Direction::West, Direction::North},
        std::pair{Direction::East, Direction::South}, std::pair{Direction::West, Direction::South}};
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const auto [x, y] = corners[k];
      if (in(x) && in(y) && !design.contains(step(cells[i], x, y))) {
        setBit(innerCorners_[k], i);
        hasInnerCorners_ = true;
      }
    }
  }
  for (auto& [shift, mask] : northEast)
    northEast_.push_back({mask, static_cast<std::uint32_t>(shift)});
  for (auto& [shift, mask] : northWest)
    northWest_.push_back({mask, static_cast<std::uint32_t>(shift)});
  for (auto& [shift, mask] : north) north_.push_back({mask, static_cast<std::uint32_t>(shift)});
  for (auto& [shift, mask] : south) south_.push_back({mask, static_cast<std::uint32_t>(shift)});
  if (words_ == 1 && north_.size() <= 1 && south_.size() <= 1 && northEast_.size() <= 1 &&
      northWest_.size() <= 1) {
    const auto one = [](const std::vector<Group>& groups) {
      OneWordGroup g;
      if (!groups.empty()) g = {groups.front().mask[0], groups.front().shift};
      return g;
    };
    oneWord_ = {true, one(north_), one(south_), one(northEast_), one(northWest_)};
  }

  // Rows and columns: maximal runs of design cells along x and along y.
  auto collectRuns = [&](Direction forward, std::vector<Mask>& out,
                         std::vector<std::size_t>& runOf) {
    const Direction back = geometry::opposite(forward);
    runOf.assign(cells_, 0);
    for (std::size_t i = 0; i < cells_; ++i) {
      if (design.contains(geometry::neighbour(cells[i], back))) continue;  // not a run start
      Mask run{};
      for (Cell c = cells[i]; design.contains(c); c = geometry::neighbour(c, forward)) {
        const auto j = static_cast<std::size_t>(design.indexOf(c));
        setBit(run, j);
        runOf[j] = out.size();
      }
      out.push_back(run);
    }
  };
  collectRuns(Direction::East, rowRuns_, rowOf_);
  collectRuns(Direction::North, columnRuns_, columnOf_);

  // Empty cells of the bounding box: label 4-connected components; a component touching the
  // box edge is outside, any other is a hole whose bordering design cells connect to each other.
  const geometry::Box box = design.bounds();
  const int w = box.width(), h = box.height();
  std::vector<int> label(static_cast<std::size_t>(w) * h, -1);
  auto at = [&](Cell c) -> int& {
    return label[static_cast<std::size_t>(c.y - box.minY) * w + (c.x - box.minX)];
  };
  std::vector<bool> componentOutside;
  for (int y = box.minY; y <= box.maxY; ++y)
    for (int x = box.minX; x <= box.maxX; ++x) {
      const Cell start{x, y};
      if (design.contains(start) || at(start) >= 0) continue;
      const int id = static_cast<int>(componentOutside.size());
      bool outside = false;
      std::vector<Cell> stack{start};
      at(start) = id;
      while (!stack.empty()) {
        const Cell c = stack.back();
        stack.pop_back();
        for (Direction d : geometry::kDirections) {
          const Cell n = geometry::neighbour(c, d);
          if (!box.contains(n)) {
            outside = true;
            continue;
          }
          if (design.contains(n) || at(n) >= 0) continue;
          at(n) = id;
          stack.push_back(n);
        }
      }
      componentOutside.push_back(outside);
    }
  std::vector<Mask> holes(componentOutside.size());
  std::vector<bool> holeUsed(componentOutside.size(), false);
  for (std::size_t i = 0; i < cells_; ++i) {
    for (Direction d : geometry::kDirections) {
      const Cell n = geometry::neighbour(cells[i], d);
      if (!box.contains(n)) {
        setBit(seeds_, i);
        continue;
      }
      if (design.contains(n)) continue;
      const auto id = static_cast<std::size_t>(at(n));
      if (componentOutside[id]) {
        setBit(seeds_, i);
      } else {
        setBit(holes[id], i);
        holeUsed[id] = true;
      }
    }
  }
  for (std::size_t id = 0; id < holes.size(); ++id)
    if (holeUsed[id]) holeBorders_.push_back(holes[id]);
  hasHoles_ = !holeBorders_.empty();
}

}  // namespace cairn::verifier
