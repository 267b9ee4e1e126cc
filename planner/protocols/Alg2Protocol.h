#pragma once
// Alg 2 (communicating blocks) as a robot protocol: robots need not know where they are; the
// blocks adjacent to a site answer whether it is attachable, and a robot about to start a new row
// or column asks for the row lock first (planner/README.md, "Robots and the simulator").

#include "planner/RobotAlgorithms.h"

namespace cairn::planner {

RobotAlgorithmInfo alg2Algorithm();  // 2: protocols alg2-fixed (default) and alg2 (literal)

}  // namespace cairn::planner
