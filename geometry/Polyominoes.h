#pragma once
// Every free polyomino of n cells (connected designs up to translation, rotation and reflection),
// each class generated once: Redelmeier's algorithm enumerates the fixed polyominoes (up to
// translation only) without repetition, and a fixed polyomino is kept exactly when it is the
// canonical representative of its class, the least of its eight images under the square's
// symmetries (geometry/SquareSymmetry.h). No set of the designs seen is kept, so memory does not
// grow with the count. The order is fixed (the order of Redelmeier's search), so the i-th design
// of a size is the same on every run: `cairn sweep` resumes by index.
//
// Counts (tests/test_sweep.cpp checks them to n = 10): hole-free ones are OEIS A000104
// (1, 1, 2, 5, 12, 35, 107, 363, 1248, 4460, 16094, 58937, 217117, 805475), all of them A000105
// (1, 1, 2, 5, 12, 35, 108, 369, 1285, 4655, 17073, 63600, 238591, 901971); a polyomino has a hole
// when an empty cell of its bounding box is not 4-connected through empty cells to the outside
// (SPEC §2 `hole`; a diagonal gap does not connect).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "geometry/Cell.h"

namespace cairn::geometry {

enum class HoleClass {
  HoleFree,   // A000104
  WithHoles,  // A000105 - A000104
  All,        // A000105
};

// Largest n accepted: a row of the canonical form is a 32-bit mask. (Far beyond what can be
// enumerated: A000105(30) is about 4.6 x 10^15.)
inline constexpr int kMaxPolyominoCells = 30;

// Calls visit(cells) for every free polyomino of exactly `n` cells of the given class, as its
// canonical representative: cells normalized (least x and y are 0) and sorted row-major
// (rowMajorLess), in the enumeration's fixed order. `cells` is only valid during the call.
// Throws std::invalid_argument unless 1 <= n <= kMaxPolyominoCells.
void forEachFreePolyomino(int n, HoleClass holes,
                          const std::function<void(const std::vector<Cell>& cells)>& visit);

// Whether some empty cell of the bounding box of `cells` is enclosed (SPEC §2 `hole`).
// \pre cells is non-empty
bool hasHole(const std::vector<Cell>& cells);

// The free polyominoes of one size and class, enumerated once and stored compactly (two bytes a
// cell), for random access by index.
class FreePolyominoes {
 public:
  FreePolyominoes(int n, HoleClass holes);

  int cells() const { return n_; }
  std::size_t size() const { return n_ == 0 ? 0 : coords_.size() / (2 * static_cast<std::size_t>(n_)); }
  // The i-th design, as forEachFreePolyomino visited it. \pre i < size()
  std::vector<Cell> operator[](std::size_t i) const;

 private:
  int n_;
  std::vector<std::uint8_t> coords_;
};

}  // namespace cairn::geometry
