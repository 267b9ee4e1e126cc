// The `cairn` binary's drop planner (planner/DropPlannerBackend.h): loaded from the module
// cairn-drops.so on the first drop, so that only a command that plans drops loads OMPL, ODE and
// Boost's libraries.
#include <string>

#include "planner/DropPlannerBackend.h"
#include "tools/FeatureModule.h"

namespace cairn::planner {

namespace {

const DropPlannerBackend& load() {
  using Entry = const DropPlannerBackend* (*)();
  const auto entry = reinterpret_cast<Entry>(
      tools::openModuleEntry("drop planning", CAIRN_DROPS_MODULE, kDropPlannerEntry, false));
  const DropPlannerBackend* table = entry();
  if (!table || table->abi != dropPlannerAbi() || !table->plan || !table->samplePath)
    throw tools::ModuleUnavailable(std::string("the module for drop planning, ") +
                                   CAIRN_DROPS_MODULE +
                                   ", belongs to another build of cairn; reinstall or rebuild it");
  return *table;
}

}  // namespace

const DropPlannerBackend& dropPlannerBackend() {
  // Loaded once, by whichever thread plans first; a failed load throws again on the next call.
  static const DropPlannerBackend& table = load();
  return table;
}

}  // namespace cairn::planner
