#include "geometry/Polyominoes.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include "geometry/SquareSymmetry.h"

namespace cairn::geometry {
namespace {

// A normalized polyomino as the bit masks of its rows, south first (bit x set for cell (x, y)).
// The canonical order of a class's images: lower height first, then the rows compared as unsigned
// integers from the south. Equal rows mean equal cell sets.
using Rows = std::array<std::uint32_t, kMaxPolyominoCells>;

// Redelmeier (1981): grows polyominoes from the origin over the cells (x, y) with y > 0, or y = 0
// and x >= 0, so that the origin is the westmost cell of the southmost row and every fixed
// polyomino is reached exactly once. `untried` holds the cells that may still be added on this
// branch; a cell is `marked` once it has been an untried candidate anywhere on the path from the
// root, so that no cell is offered twice.
class Redelmeier {
 public:
  Redelmeier(int n, HoleClass holes, const std::function<void(const std::vector<Cell>&)>& visit)
      : n_(n),
        width_(2 * n + 1),
        holes_(holes),
        visit_(visit),
        marked_(static_cast<std::size_t>(width_) * (n + 1), 0) {
    out_.reserve(static_cast<std::size_t>(n));
  }

  void run() {
    Untried first{};
    first.cells[0] = index({0, 0});
    first.count = 1;
    marked_[static_cast<std::size_t>(first.cells[0])] = 1;
    grow(first, 0);
  }

 private:
  struct Untried {
    std::array<int, 4 * kMaxPolyominoCells + 4> cells;
    int count = 0;
  };

  int index(Cell c) const { return c.y * width_ + (c.x + n_); }
  Cell cellAt(int i) const { return {i % width_ - n_, i / width_}; }
  static bool allowed(Cell c) { return c.y > 0 || (c.y == 0 && c.x >= 0); }

  void grow(Untried untried, int depth) {
    while (untried.count > 0) {
      const int c = untried.cells[static_cast<std::size_t>(--untried.count)];
      poly_[static_cast<std::size_t>(depth)] = cellAt(c);
      if (depth + 1 == n_) {
        leaf();
        continue;
      }
      Untried next = untried;
      std::array<int, 4> added{};
      int addedCount = 0;
      const Cell cell = cellAt(c);
      for (Direction d : kDirections) {
        const Cell nb = neighbour(cell, d);
        if (!allowed(nb)) continue;
        const int i = index(nb);
        if (marked_[static_cast<std::size_t>(i)]) continue;
        marked_[static_cast<std::size_t>(i)] = 1;
        next.cells[static_cast<std::size_t>(next.count++)] = i;
        added[static_cast<std::size_t>(addedCount++)] = i;
      }
      grow(next, depth + 1);
      for (int j = 0; j < addedCount; ++j) marked_[static_cast<std::size_t>(added[j])] = 0;
    }
  }

  // Rows of the image of the current polyomino under s; its height in `height`.
  void imageRows(Symmetry s, Rows& rows, int& height) const {
    int minX = 1 << 20, minY = 1 << 20, maxY = -(1 << 20);
    std::array<Cell, kMaxPolyominoCells> image;
    for (int i = 0; i < n_; ++i) {
      const Cell c = s.apply(poly_[static_cast<std::size_t>(i)]);
      image[static_cast<std::size_t>(i)] = c;
      minX = std::min(minX, c.x), minY = std::min(minY, c.y), maxY = std::max(maxY, c.y);
    }
    height = maxY - minY + 1;
    std::fill(rows.begin(), rows.begin() + height, 0u);
    for (int i = 0; i < n_; ++i) {
      const Cell c = image[static_cast<std::size_t>(i)];
      rows[static_cast<std::size_t>(c.y - minY)] |= std::uint32_t{1} << (c.x - minX);
    }
  }

  void leaf() {
    int minX = 1 << 20, maxX = -(1 << 20), maxY = 0;
    for (int i = 0; i < n_; ++i) {
      const Cell c = poly_[static_cast<std::size_t>(i)];
      minX = std::min(minX, c.x), maxX = std::max(maxX, c.x), maxY = std::max(maxY, c.y);
    }
    const int h = maxY + 1, w = maxX - minX + 1;
    // The four images that swap the axes have height w: lower when w < h, so this one is not
    // canonical, and higher when w > h, so they need no comparison.
    if (w < h) return;
    Rows self{};
    for (int i = 0; i < n_; ++i) {
      const Cell c = poly_[static_cast<std::size_t>(i)];
      self[static_cast<std::size_t>(c.y)] |= std::uint32_t{1} << (c.x - minX);
    }
    Rows other{};
    for (std::uint8_t s = 1; s < 8; ++s) {
      const bool swaps = (s & 1) != 0;
      if (swaps && w != h) continue;
      int height = 0;
      imageRows(Symmetry(s), other, height);
      if (std::lexicographical_compare(other.begin(), other.begin() + h, self.begin(),
                                       self.begin() + h))
        return;
    }
    if (holes_ != HoleClass::All) {
      const bool holed = rowsHaveHole(self, w, h);
      if (holed != (holes_ == HoleClass::WithHoles)) return;
    }
    out_.clear();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if ((self[static_cast<std::size_t>(y)] >> x) & 1u) out_.push_back({x, y});
    visit_(out_);
  }

 public:
  // Flood fill of the empty cells from the frame around the bounding box, a row mask at a time.
  static bool rowsHaveHole(const Rows& rows, int w, int h) {
    // Padded by one empty row and column on every side; bit x + 1 is column x.
    std::array<std::uint64_t, kMaxPolyominoCells + 2> free{}, reached{};
    const std::uint64_t all = (std::uint64_t{1} << (w + 2)) - 1;
    for (int y = 0; y < h + 2; ++y) {
      const std::uint64_t r =
          y >= 1 && y <= h ? static_cast<std::uint64_t>(rows[static_cast<std::size_t>(y - 1)]) << 1
                           : 0;
      free[static_cast<std::size_t>(y)] = ~r & all;
    }
    const std::uint64_t frame = 1 | (std::uint64_t{1} << (w + 1));
    for (int y = 0; y < h + 2; ++y)
      reached[static_cast<std::size_t>(y)] =
          (y == 0 || y == h + 1 ? all : frame) & free[static_cast<std::size_t>(y)];
    for (bool changed = true; changed;) {
      changed = false;
      for (int y = 1; y <= h; ++y) {
        const auto i = static_cast<std::size_t>(y);
        const std::uint64_t r = reached[i];
        std::uint64_t grown =
            (r | (r << 1) | (r >> 1) | reached[i - 1] | reached[i + 1]) & free[i];
        // Spread along the row through runs of empty cells at once.
        for (std::uint64_t prev = 0; prev != grown;) {
          prev = grown;
          grown |= ((grown << 1) | (grown >> 1)) & free[i];
        }
        if (grown != r) reached[i] = grown, changed = true;
      }
    }
    for (int y = 1; y <= h; ++y)
      if (reached[static_cast<std::size_t>(y)] != free[static_cast<std::size_t>(y)]) return true;
    return false;
  }

 private:
  int n_;
  int width_;
  HoleClass holes_;
  const std::function<void(const std::vector<Cell>&)>& visit_;
  std::vector<std::uint8_t> marked_;
  std::array<Cell, kMaxPolyominoCells> poly_{};
  std::vector<Cell> out_;
};

}  // namespace

void forEachFreePolyomino(int n, HoleClass holes,
                          const std::function<void(const std::vector<Cell>& cells)>& visit) {
  if (n < 1 || n > kMaxPolyominoCells)
    throw std::invalid_argument("polyominoes of " + std::to_string(n) +
                                " cells: expected 1 to " + std::to_string(kMaxPolyominoCells));
  Redelmeier(n, holes, visit).run();
}

bool hasHole(const std::vector<Cell>& cells) {
  const std::vector<Cell> norm = normalized(cells);
  int w = 0, h = 0;
  for (Cell c : norm) w = std::max(w, c.x + 1), h = std::max(h, c.y + 1);
  if (w > kMaxPolyominoCells || h > kMaxPolyominoCells) {
    // Beyond the row masks: a plain flood fill over the padded box.
    const int W = w + 2, H = h + 2;
    std::vector<char> state(static_cast<std::size_t>(W) * H, 0);  // 1 design, 2 reached
    for (Cell c : norm) state[static_cast<std::size_t>(c.y + 1) * W + (c.x + 1)] = 1;
    std::vector<int> stack{0};
    state[0] = 2;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int x = i % W, y = i / W;
      for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
        char& s = state[static_cast<std::size_t>(ny) * W + nx];
        if (s != 0) continue;
        s = 2;
        stack.push_back(ny * W + nx);
      }
    }
    return std::count(state.begin(), state.end(), 0) != 0;
  }
  Rows rows{};
  for (Cell c : norm) rows[static_cast<std::size_t>(c.y)] |= std::uint32_t{1} << c.x;
  return Redelmeier::rowsHaveHole(rows, w, h);
}

FreePolyominoes::FreePolyominoes(int n, HoleClass holes) : n_(n) {
  forEachFreePolyomino(n, holes, [this](const std::vector<Cell>& cells) {
    for (Cell c : cells) {
      coords_.push_back(static_cast<std::uint8_t>(c.x));
      coords_.push_back(static_cast<std::uint8_t>(c.y));
    }
  });
}

std::vector<Cell> FreePolyominoes::operator[](std::size_t i) const {
  std::vector<Cell> cells(static_cast<std::size_t>(n_));
  const std::size_t base = i * 2 * static_cast<std::size_t>(n_);
  for (std::size_t j = 0; j < cells.size(); ++j)
    cells[j] = {coords_[base + 2 * j], coords_[base + 2 * j + 1]};
  return cells;
}

}  // namespace cairn::geometry
