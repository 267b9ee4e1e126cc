#pragma once
// Following the perimeter of a set of occupied lattice cells counterclockwise (SPEC §5; the
// paper's "follow perimeter counterclockwise"). Pure lattice geometry: which cells are occupied is
// a predicate the caller supplies; nothing here knows about designs, rules or robots' goals.
//
// A pose stands on an empty site with an occupied cell on its left. One step of perimeter
// following is exactly one of: turn right on the spot at an inner corner (the site ahead is
// occupied), move straight along a wall (ahead is empty and the cell ahead-left is occupied), or
// round an outer corner (both empty: move ahead and then left, ending with the same occupied cell
// on the left). Poses correspond one to one to the faces between an occupied and an empty cell
// (the face on the pose's left), and the step is a bijection on those faces; its orbits are the
// boundary contours, one per 4-connected empty region touching the occupied set. A pose never
// leaves the empty region it starts in, so a walker that starts outside cannot enter a hole.

#include <string>
#include <unordered_set>
#include <vector>

#include "geometry/Cell.h"

namespace cairn::geometry {

struct Pose {
  Cell site;  // the empty site the walker stands on
  Direction heading = Direction::East;

  friend constexpr bool operator==(Pose a, Pose b) = default;
};

constexpr Cell leftCell(Pose p) { return neighbour(p.site, leftOf(p.heading)); }
constexpr Cell aheadCell(Pose p) { return neighbour(p.site, p.heading); }

enum class PerimeterMove : std::uint8_t {
  TurnRight,    // inner corner: the site ahead is occupied; stay on the site
  Straight,     // along a wall: one site ahead
  RoundCorner,  // outer corner: ahead, then ahead-left, turning left (a left turn)
};

constexpr Pose apply(Pose p, PerimeterMove m) {
  switch (m) {
    case PerimeterMove::TurnRight:
      return {p.site, rightOf(p.heading)};
    case PerimeterMove::Straight:
      return {aheadCell(p), p.heading};
    case PerimeterMove::RoundCorner:
      return {neighbour(aheadCell(p), leftOf(p.heading)), leftOf(p.heading)};
  }
  return p;
}

// `occupied(Cell) -> bool` for every template below.

// \pre isPerimeterPose(p, occupied)
template <class Occupied>
PerimeterMove nextMove(Pose p, const Occupied& occupied) {
  const Cell ahead = aheadCell(p);
  if (occupied(ahead)) return PerimeterMove::TurnRight;
  if (occupied(neighbour(ahead, leftOf(p.heading)))) return PerimeterMove::Straight;
  return PerimeterMove::RoundCorner;
}

// The next pose counterclockwise. \pre isPerimeterPose(p, occupied); then so is the result.
template <class Occupied>
Pose nextPose(Pose p, const Occupied& occupied) {
  return apply(p, nextMove(p, occupied));
}

template <class Occupied>
bool isPerimeterPose(Pose p, const Occupied& occupied) {
  return !occupied(p.site) && occupied(leftCell(p));
}

// A pose on the outer contour: standing south of `lowest`, facing east.
// \pre `lowest` is occupied and no occupied cell lies further south (smaller y), so the site below
// it, and every site south of that, is empty and connected to infinity.
constexpr Pose outerPoseBelow(Cell lowest) {
  return {neighbour(lowest, Direction::South), Direction::East};
}

// Every pose of the contour through `start`, in counterclockwise order, `start` first.
// \pre isPerimeterPose(start, occupied)
template <class Occupied>
std::vector<Pose> contour(Pose start, const Occupied& occupied) {
  std::vector<Pose> out;
  Pose p = start;
  do {
    out.push_back(p);
    p = nextPose(p, occupied);
  } while (p != start);
  return out;
}

// Convenience for callers holding plain cell lists (tests, reports, the simulator's set-up):
// the outer contour of `cells`, starting below the south-westmost cell. Empty when `cells` is.
std::vector<Pose> outerContour(const std::vector<Cell>& cells);

// The occupancy predicate of a cell list.
class CellOccupancy {
 public:
  explicit CellOccupancy(const std::vector<Cell>& cells) : cells_(cells.begin(), cells.end()) {}
  bool operator()(Cell c) const { return cells_.count(c) != 0; }

 private:
  std::unordered_set<Cell, CellHash> cells_;
};

std::string_view toString(PerimeterMove m);
// "(x, y) facing east"
std::string toString(Pose p);

}  // namespace cairn::geometry
