#include "planner/FootprintChecker.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace cairn::planner {

using Eigen::Rotation2Dd;
using Eigen::Vector2d;

bool overlapsCell(const OrientedBox& box, geometry::Cell cell) {
  const Vector2d c(cell.x, cell.y);
  const Rotation2Dd r(box.yaw);
  const Vector2d u = r * Vector2d::UnitX();
  const Vector2d v = r * Vector2d::UnitY();
  const Vector2d d = box.centre - c;
  // Four candidate axes: the square's (x, y) and the box's (u, v). On each, the projected
  // half-widths are summed; a strictly larger centre distance separates.
  const auto separated = [&](const Vector2d& axis) {
    const double boxHalf =
        box.halfExtent.x() * std::abs(u.dot(axis)) + box.halfExtent.y() * std::abs(v.dot(axis));
    const double squareHalf = 0.5 * (std::abs(axis.x()) + std::abs(axis.y()));
    return std::abs(d.dot(axis)) > boxHalf + squareHalf;
  };
  return !(separated(Vector2d::UnitX()) || separated(Vector2d::UnitY()) || separated(u) ||
           separated(v));
}

FootprintChecker::FootprintChecker(RobotModel model, const std::vector<geometry::Cell>& placed,
                                   double margin)
    : model_(model), margin_(margin), placed_(placed.begin(), placed.end()) {}

OrientedBox FootprintChecker::baseBox(const Pose& p) const {
  return {Vector2d(p.x, p.y), p.yaw,
          Vector2d(model_.baseLength / 2 + margin_, model_.baseWidth / 2 + margin_)};
}

Vector2d FootprintChecker::heldCentre(const Pose& p) const {
  return Vector2d(p.x, p.y) +
         Rotation2Dd(p.yaw) * Vector2d(model_.gripperForward, model_.gripperLeft);
}

OrientedBox FootprintChecker::heldBox(const Pose& p) const {
  return {heldCentre(p), p.yaw, Vector2d(0.5 + margin_, 0.5 + margin_)};
}

Pose FootprintChecker::poseForHeld(const Vector2d& held, double yaw) const {
  const Vector2d base =
      held - Rotation2Dd(yaw) * Vector2d(model_.gripperForward, model_.gripperLeft);
  return {base.x(), base.y(), yaw};
}

bool FootprintChecker::collides(const OrientedBox& box) const {
  // Only cells whose squares meet the box's axis-aligned hull can touch it.
  const double c = std::abs(std::cos(box.yaw)), s = std::abs(std::sin(box.yaw));
  const double hx = box.halfExtent.x() * c + box.halfExtent.y() * s;
  const double hy = box.halfExtent.x() * s + box.halfExtent.y() * c;
  const int x0 = static_cast<int>(std::floor(box.centre.x() - hx - 0.5));
  const int x1 = static_cast<int>(std::ceil(box.centre.x() + hx + 0.5));
  const int y0 = static_cast<int>(std::floor(box.centre.y() - hy - 0.5));
  const int y1 = static_cast<int>(std::ceil(box.centre.y() + hy + 0.5));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (placed_.count({x, y}) && overlapsCell(box, {x, y})) return true;
  return false;
}

double FootprintChecker::reach() const {
  double r = std::hypot(model_.baseLength / 2 + margin_, model_.baseWidth / 2 + margin_);
  if (model_.gripper == GripperMode::Planar)
    r = std::max(r, std::hypot(std::abs(model_.gripperForward) + 0.5 + margin_,
                               std::abs(model_.gripperLeft) + 0.5 + margin_));
  return r;
}

bool FootprintChecker::isValid(const Pose& p) const {
  if (!baseFree(p)) return false;
  return model_.gripper == GripperMode::Overhead || heldFree(p);
}

}  // namespace cairn::planner
