#pragma once
// A random design for tests that compare two searches on many shapes.

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"

namespace cairn::test {

// A random polyomino of `n` cells grown from (0, 0), with the marker moved to a random cell.
// Growth picks among all empty neighbours, so holes and ragged rows occur. The same rng state
// gives the same design.
inline geometry::ShapeMap randomDesign(std::mt19937& rng, int n) {
  using geometry::Cell;
  std::vector<Cell> cells{{0, 0}};
  std::set<Cell> have{{0, 0}};
  while (static_cast<int>(cells.size()) < n) {
    std::vector<Cell> frontier;
    for (Cell c : cells)
      for (geometry::Direction d : geometry::kDirections)
        if (!have.count(neighbour(c, d))) frontier.push_back(neighbour(c, d));
    std::sort(frontier.begin(), frontier.end());
    frontier.erase(std::unique(frontier.begin(), frontier.end()), frontier.end());
    const Cell pick =
        frontier[std::uniform_int_distribution<std::size_t>(0, frontier.size() - 1)(rng)];
    cells.push_back(pick);
    have.insert(pick);
  }
  const geometry::ShapeMap s(cells);
  const Cell marker = s.cells()[std::uniform_int_distribution<std::size_t>(0, s.size() - 1)(rng)];
  return s.withMarkerAt(marker);
}

}  // namespace cairn::test
