#pragma once
// The exact collision test behind drop planning: the robot's oriented base rectangle (and, in
// planar mode, the held block's oriented square) against the axis-aligned unit squares of the
// placed blocks, by the separating axis theorem. No OMPL here, so tests and reports can use it.
//
// Contact counts as collision: shapes are closed sets and only a strictly positive gap on some
// axis separates them. This is the conservative reading a real robot needs (a held block exactly
// one wide cannot be slid between two blocks one apart), and it makes "blocks on opposite sides"
// leave no clearance in planar mode.

#include <Eigen/Core>
#include <unordered_set>
#include <vector>

#include "geometry/Cell.h"
#include "planner/Pose.h"
#include "planner/RobotModel.h"

namespace cairn::planner {

struct OrientedBox {
  Eigen::Vector2d centre{0, 0};
  double yaw = 0;  // rotation of the box's first axis from east, radians
  Eigen::Vector2d halfExtent{0.5, 0.5};
};

// True when the closed box and the closed unit square of `cell` intersect (touching included).
bool overlapsCell(const OrientedBox& box, geometry::Cell cell);

// Thread-safe for concurrent const use (it holds only immutable data).
class FootprintChecker {
 public:
  // `margin` grows every robot shape by that much on each side (the planner plans with a
  // margin and re-checks with none; see DropPlanner.cpp). \pre margin >= 0
  FootprintChecker(RobotModel model, const std::vector<geometry::Cell>& placed,
                   double margin = 0.0);

  const RobotModel& model() const { return model_; }
  OrientedBox baseBox(const Pose& p) const;
  OrientedBox heldBox(const Pose& p) const;
  // Where the gripper holds the block centre for a base pose.
  Eigen::Vector2d heldCentre(const Pose& p) const;
  // The base pose that puts the held block centre at `held` with heading `yaw`.
  Pose poseForHeld(const Eigen::Vector2d& held, double yaw) const;

  bool collides(const OrientedBox& box) const;
  bool baseFree(const Pose& p) const { return !collides(baseBox(p)); }
  bool heldFree(const Pose& p) const { return !collides(heldBox(p)); }
  // The planner's validity: base free, and in planar mode the held block free too.
  bool isValid(const Pose& p) const;
  // The farthest any point of the checked shapes (base, and held block in planar mode, margin
  // included) lies from the base centre: bounds how far a motion sweeps them.
  double reach() const;

 private:
  RobotModel model_;
  double margin_;
  std::unordered_set<geometry::Cell, geometry::CellHash> placed_;
};

}  // namespace cairn::planner
