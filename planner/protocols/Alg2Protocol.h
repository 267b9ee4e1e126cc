#pragma once
// Alg 2 (communicating blocks) as a robot protocol: robots need not know where they are; the
// blocks adjacent to a site answer whether it is attachable, and a robot about to start a new row
// or column asks for the row lock first (planner/README.md, "Robots and the simulator").

#include <cstdint>

#include "planner/RobotAlgorithms.h"
#include "planner/Swarm.h"

namespace cairn::planner {

// Alg 2's one protocol flag (RobotState::flags bit 1): a row-lock request is out for the site
// the robot stands on.
constexpr std::uint8_t kRequestingFlag = 2;
inline bool requestsRowLock(const RobotState& o) { return (o.flags & kRequestingFlag) != 0; }

RobotAlgorithmInfo alg2Algorithm();  // 2: protocols alg2-fixed (default) and alg2 (literal)

}  // namespace cairn::planner
