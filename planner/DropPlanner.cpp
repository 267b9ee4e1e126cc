// DropPlanner.h's functions call the OMPL implementation through the table the program chose
// (planner/DropPlannerBackend.h): linked in, or loaded from its module on the first drop.
#include "planner/DropPlanner.h"

#include "geometry/EnumNames.h"
#include "planner/DropPlannerBackend.h"
#include "verifier/Interrupt.h"

namespace cairn::planner {

std::string toString(DropFailure f) {
  static constexpr geometry::EnumNames<DropFailure, 5> kNames(
      {"none", "no-clearance", "no-start", "no-approach", "recheck-failed"});
  return std::string(kNames[f]);
}

DropResult DropPlanner::plan(const DropRequest& request) const {
  return dropPlannerBackend().plan(model_, request, verifier::interruptFlag());
}

std::vector<Pose> samplePath(const RobotModel& robot, const std::vector<Pose>& waypoints,
                             double spacing) {
  // An empty path needs no curve: a failed drop's (no waypoints) loads nothing.
  if (waypoints.empty()) return {};
  return dropPlannerBackend().samplePath(robot, waypoints, spacing);
}

}  // namespace cairn::planner
