#pragma once
// Alg 1, lines 5–13, as a step function: the one definition of the inert-block algorithm that the
// verifier's `alg1` rule set drives now and the multi-robot simulator drives later.
//
// The paper's loop, for a robot holding a block and knowing its position exactly:
//
//   seen-row-start <- false
//   while still holding block:
//     if (site should have a block) and
//        ((site just ahead has a block) or (seen-row-start and at end-of-row)):  attach here
//     else:
//       if at end-of-row: seen-row-start <- true
//       follow perimeter counterclockwise
//
// "End-of-row": the robot is about to turn a corner to the left (an outer corner: its next
// perimeter move is geometry::PerimeterMove::RoundCorner), or the site directly ahead is not in the
// design. "Site just ahead has a block" is the inner corner (the next move is TurnRight). A turn
// on the spot is one step, and the test runs again at the new heading (the paper's "at each site"
// is read as "at each pose": the checks depend on the heading).
//
// The robot's state is (pose, seen-row-start); the flag never returns to false, so a robot that
// never attaches walks round its contour once with each flag value at most and then repeats.

#include <cstddef>
#include <optional>
#include <string>

#include "geometry/Perimeter.h"
#include "geometry/ShapeMap.h"
#include "verifier/PartialStructure.h"

namespace cairn::verifier {

struct Alg1Robot {
  geometry::Pose pose;
  bool seenRowStart = false;

  friend constexpr bool operator==(const Alg1Robot& a, const Alg1Robot& b) = default;
};

struct Alg1Step {
  bool attach = false;  // the robot attaches its block at robot.pose.site
  Alg1Robot next;       // when !attach: the robot after one step of perimeter following
};

// A World answers `bool occupied(Cell)` (a block is there) and `bool inDesign(Cell)` (the design
// wants a block there). DesignWorld is the verifier's: design S and structure P as a bit set.
struct DesignWorld {
  const geometry::ShapeMap& design;
  CellSetView structure;

  bool occupied(geometry::Cell c) const {
    const int i = design.indexOf(c);
    return i >= 0 && structure.test(static_cast<std::size_t>(i));
  }
  bool inDesign(geometry::Cell c) const { return design.indexOf(c) >= 0; }
};

// Lines 7–13 once. \pre geometry::isPerimeterPose(robot.pose, world.occupied)
template <class World>
Alg1Step alg1Step(const Alg1Robot& robot, const World& world) {
  const auto occupied = [&world](geometry::Cell c) { return world.occupied(c); };
  const geometry::PerimeterMove move = geometry::nextMove(robot.pose, occupied);
  const bool aheadHasBlock = move == geometry::PerimeterMove::TurnRight;
  const bool endOfRow = move == geometry::PerimeterMove::RoundCorner ||
                        !world.inDesign(geometry::aheadCell(robot.pose));
  if (world.inDesign(robot.pose.site) && (aheadHasBlock || (robot.seenRowStart && endOfRow)))
    return {true, robot};
  return {false, {geometry::apply(robot.pose, move), robot.seenRowStart || endOfRow}};
}

struct Alg1Run {
  std::optional<geometry::Pose> attachedAt;  // empty: the robot circles forever
  std::size_t steps = 0;                     // perimeter steps taken before attaching
};

// Drives alg1Step from `start` on a structure that does not change meanwhile (one robot), until
// the robot attaches or its (pose, flag) state repeats, which it then would forever.
// \pre geometry::isPerimeterPose(start.pose, world.occupied)
template <class World>
Alg1Run runAlg1(const Alg1Robot& start, const World& world) {
  Alg1Robot robot = start;
  // The first state with the flag set: once the flag is true the walk is periodic from there.
  std::optional<Alg1Robot> firstFlagged;
  if (start.seenRowStart) firstFlagged = start;
  for (std::size_t steps = 0;; ++steps) {
    const Alg1Step s = alg1Step(robot, world);
    if (s.attach) return {robot.pose, steps};
    robot = s.next;
    if (robot.seenRowStart && !firstFlagged) {
      firstFlagged = robot;
    } else if (robot == start || (firstFlagged && robot == *firstFlagged)) {
      // Perimeter following is a bijection on poses, so every orbit is a cycle and one of these
      // two states recurs.
      return {std::nullopt, steps + 1};
    }
  }
}

// "(x, y) facing east, seen-row-start"
std::string toString(const Alg1Robot& robot);

}  // namespace cairn::verifier
