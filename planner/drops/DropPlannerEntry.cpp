// The entry point of the module cairn_drops (planner/DropPlannerBackend.h): the only symbol the
// module exports.
#include "planner/DropPlannerBackend.h"

extern "C" __attribute__((visibility("default"))) const cairn::planner::DropPlannerBackend*
cairn_drop_planner_backend() {
  return &cairn::planner::omplDropPlanner();
}
