#pragma once
// A lattice site of Z^2 (SPEC §1): x grows east, y grows north.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace cairn::geometry {

struct Cell {
  int x = 0;
  int y = 0;

  friend constexpr bool operator==(Cell a, Cell b) = default;
  friend constexpr auto operator<=>(Cell a, Cell b) = default;
  constexpr Cell operator+(Cell o) const { return {x + o.x, y + o.y}; }
  constexpr Cell operator-(Cell o) const { return {x - o.x, y - o.y}; }
};

// The four faces of a block, in counterclockwise order starting east, so that
// turning left is +1 and turning right is -1 modulo 4.
enum class Direction : std::uint8_t { East = 0, North = 1, West = 2, South = 3 };

inline constexpr std::array<Direction, 4> kDirections = {Direction::East, Direction::North,
                                                         Direction::West, Direction::South};

constexpr Cell step(Direction d) {
  switch (d) {
    case Direction::East: return {1, 0};
    case Direction::North: return {0, 1};
    case Direction::West: return {-1, 0};
    case Direction::South: return {0, -1};
  }
  return {0, 0};
}

constexpr Cell neighbour(Cell c, Direction d) { return c + step(d); }
constexpr Direction opposite(Direction d) {
  return static_cast<Direction>((static_cast<int>(d) + 2) % 4);
}
constexpr Direction leftOf(Direction d) {
  return static_cast<Direction>((static_cast<int>(d) + 1) % 4);
}
constexpr Direction rightOf(Direction d) {
  return static_cast<Direction>((static_cast<int>(d) + 3) % 4);
}
constexpr bool isHorizontal(Direction d) { return d == Direction::East || d == Direction::West; }

std::string_view toString(Direction d);
// Accepts exactly the lower-case names used in shape files: north, south, east, west.
std::optional<Direction> parseDirection(std::string_view s);
// "(x, y)", as in every message a person reads.
std::string toString(Cell c);

struct CellHash {
  std::size_t operator()(Cell c) const noexcept {
    return std::hash<std::uint64_t>{}((static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x))
                                       << 32) |
                                      static_cast<std::uint32_t>(c.y));
  }
};

// Inclusive integer bounding box; empty when minX > maxX.
struct Box {
  int minX = 0, minY = 0, maxX = -1, maxY = -1;
  bool empty() const { return minX > maxX || minY > maxY; }
  int width() const { return empty() ? 0 : maxX - minX + 1; }
  int height() const { return empty() ? 0 : maxY - minY + 1; }
  bool contains(Cell c) const { return c.x >= minX && c.x <= maxX && c.y >= minY && c.y <= maxY; }
  void include(Cell c);
};

}  // namespace cairn::geometry
