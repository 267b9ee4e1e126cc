// The drop planner linked into the program (library cairn_drops_linked): for the programs whose
// start-up time matters little, the tests and the Python module (planner/DropPlannerBackend.h).
#include "planner/DropPlannerBackend.h"

namespace cairn::planner {

const DropPlannerBackend& dropPlannerBackend() { return omplDropPlanner(); }

}  // namespace cairn::planner
