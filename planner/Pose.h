#pragma once
// A planar robot pose in block units: base centre (x, y) in the grid frame of SPEC §1 (cell
// (i, j) is the closed unit square centred at (i, j)), heading yaw in radians, 0 = east.

namespace cairn::planner {

struct Pose {
  double x = 0;
  double y = 0;
  double yaw = 0;
};

}  // namespace cairn::planner
