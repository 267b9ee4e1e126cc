#pragma once
// What DropPlanner.h's functions call: the OMPL drop planner (planner/drops/OmplDropPlanner.cpp)
// as a table of functions, so that a program can either link it in or load it on first use from
// a module of its own (OMPL, ODE and Boost's libraries then load only for a command that plans a
// drop; every other command starts without them). Each program that calls DropPlanner.h defines
// dropPlannerBackend() once: the tests, the benchmarks and the Python module link
// cairn_drops_linked (planner/drops/LinkedDropPlanner.cpp), the `cairn` binary loads its module
// (tools/DropPlannerModule.cpp).

#include <atomic>
#include <vector>

#include "planner/DropPlanner.h"

namespace cairn::planner {

struct DropPlannerBackend {
  // The layout of the types the table passes, which a module built from other sources would
  // not share; a loader refuses a module whose value differs from its own.
  unsigned abi = 0;
  // DropPlanner::plan with `model`; polls `interrupt` (the caller's verifier::interruptFlag(): a
  // module has its own copy of that flag, which no signal handler sets).
  DropResult (*plan)(const RobotModel& model, const DropRequest& request,
                     const std::atomic<bool>& interrupt) = nullptr;
  std::vector<Pose> (*samplePath)(const RobotModel& robot, const std::vector<Pose>& waypoints,
                                  double spacing) = nullptr;
};

// The table's version (raised when its functions change) and the sizes of the types it passes,
// which a module left over from another build would get wrong; compared within one build's
// binaries.
constexpr unsigned dropPlannerAbi() {
  constexpr unsigned kVersion = 1;
  return static_cast<unsigned>(kVersion + 16u * (sizeof(DropRequest) + 3u * sizeof(DropResult) +
                                                 7u * sizeof(RobotModel) + 13u * sizeof(Pose)));
}

// The table of the OMPL implementation, from the translation unit that includes OMPL.
const DropPlannerBackend& omplDropPlanner();

// The table this program uses; defined once per program (see the top of this file). May throw
// what loading a module throws (the binary's ModuleUnavailable, tools/FeatureModule.h).
const DropPlannerBackend& dropPlannerBackend();

// The module's entry point: the C name a loader looks up, returning omplDropPlanner().
inline constexpr const char* kDropPlannerEntry = "cairn_drop_planner_backend";

}  // namespace cairn::planner
