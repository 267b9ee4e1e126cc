#pragma once
// The eight symmetries of the square lattice that fix the origin (the dihedral group D4): the
// rotations by 0, 90, 180 and 270 degrees counterclockwise, and each of them after the reflection
// x -> -x. They act on cells, on faces (Direction) and on designs; `cairn sweep` uses them to
// enumerate free polyominoes and to count a marker once per orbit of a design's own symmetries.

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "geometry/Cell.h"

namespace cairn::geometry {

class Symmetry {
 public:
  // Index 0-3: rotation by 90 x index degrees counterclockwise; 4-7: the reflection x -> -x,
  // then rotation by 90 x (index - 4) degrees.
  constexpr Symmetry() = default;  // the identity
  constexpr explicit Symmetry(std::uint8_t index) : index_(index & 7) {}

  constexpr std::uint8_t index() const { return index_; }
  constexpr bool isRotation() const { return index_ < 4; }

  constexpr Cell apply(Cell c) const {
    const Cell r = index_ < 4 ? c : Cell{-c.x, c.y};
    switch (index_ & 3) {
      case 0: return r;
      case 1: return {-r.y, r.x};
      case 2: return {-r.x, -r.y};
      default: return {r.y, -r.x};
    }
  }
  constexpr Direction apply(Direction d) const {
    const Cell s = apply(step(d));
    for (Direction e : kDirections)
      if (step(e) == s) return e;
    return d;
  }

  // (a * b).apply(c) == a.apply(b.apply(c))
  friend constexpr Symmetry operator*(Symmetry a, Symmetry b) {
    for (std::uint8_t i = 0; i < 8; ++i) {
      const Symmetry s(i);
      if (s.apply(Cell{1, 0}) == a.apply(b.apply(Cell{1, 0})) &&
          s.apply(Cell{0, 1}) == a.apply(b.apply(Cell{0, 1})))
        return s;
    }
    return Symmetry(0);
  }
  constexpr Symmetry inverse() const {
    for (std::uint8_t i = 0; i < 8; ++i)
      if ((Symmetry(i) * *this).index_ == 0) return Symmetry(i);
    return Symmetry(0);
  }

  friend constexpr bool operator==(Symmetry a, Symmetry b) = default;

 private:
  std::uint8_t index_ = 0;
};

inline constexpr std::array<Symmetry, 8> kSymmetries = {
    Symmetry(0), Symmetry(1), Symmetry(2), Symmetry(3),
    Symmetry(4), Symmetry(5), Symmetry(6), Symmetry(7)};

// "identity", "rotate 90", "rotate 180", "rotate 270", "reflect", "reflect, rotate 90", ...
std::string_view toString(Symmetry s);

// `cells` moved so that the least x and the least y are 0, sorted row-major (rowMajorLess):
// the normal form in which two designs are equal up to translation exactly when equal.
std::vector<Cell> normalized(std::vector<Cell> cells);

// The image of `cells` under `s`, normalized.
std::vector<Cell> transformed(const std::vector<Cell>& cells, Symmetry s);

// The symmetries s with transformed(cells, s) == normalized(cells): the design's own symmetry
// group (its stabilizer in D4), identity first.
std::vector<Symmetry> stabilizer(const std::vector<Cell>& cells);

}  // namespace cairn::geometry
