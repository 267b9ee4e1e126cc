// The `cairn` binary's drop planner (planner/DropPlannerBackend.h): loaded from the module
// cairn-drops.so on the first drop, so that only a command that plans drops loads OMPL, ODE and
// Boost's libraries.
#include "planner/DropPlannerBackend.h"
#include "tools/FeatureModule.h"

namespace cairn::planner {

namespace {

const DropPlannerBackend& load() {
  return tools::openModuleTable<DropPlannerBackend>(
      "drop planning", CAIRN_DROPS_MODULE, kDropPlannerEntry, false, dropPlannerAbi(),
      [](const DropPlannerBackend& t) { return t.plan && t.samplePath; });
}

}  // namespace

const DropPlannerBackend& dropPlannerBackend() {
  // Loaded once, by whichever thread plans first; a failed load throws again on the next call.
  static const DropPlannerBackend& table = load();
  return table;
}

}  // namespace cairn::planner
