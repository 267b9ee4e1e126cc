#pragma once
// A picture-ready view of a multi-robot build at one moment: what the simulator hands to its
// snapshot callback and what reports/SwarmSvg.h draws (the colours of the paper's Figs. 3 and 6).
// Plain data, so that the renderers need not know the step machines.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"

namespace cairn::planner {

struct RobotMark {
  int id = 0;
  geometry::Cell site;  // marker-relative; the site the robot stands on
  geometry::Direction heading = geometry::Direction::East;
  bool carrying = true;  // brown when carrying a block
  bool lost = false;     // 1B: found no known label in a full tour
};

struct SwarmView {
  const geometry::ShapeMap* design = nullptr;  // grey: design sites still empty; black: the rest
  // Attached blocks, marker-relative, including misplaced ones outside the design.
  std::vector<geometry::Cell> blocks;
  std::vector<RobotMark> robots;  // robots at the structure (not those away at the cache)
  // Alg 2 only: faces[i] holds the face states of blocks[i] in the order east, north, west,
  // south, as verifier::FaceState values (0 closed, 1 open, 2 corner, 3 done). Empty otherwise.
  std::vector<std::array<std::uint8_t, 4>> faces;
  std::string caption;     // e.g. "1A, tick 120, 37 of 100 blocks"
  std::uint64_t tick = 0;  // the simulator's tick (0: before the first)
};

}  // namespace cairn::planner
