// The `cairn` binary's feature modules (tools/FeatureModule.h): the drop planner loaded from
// cairn-drops.so plans exactly what the linked one plans (planner/DropPlannerBackend.h), polls
// the interrupt flag its caller hands it, and a module that is missing or lacks its entry point
// is refused with a message naming it. The MPI module runs under mpirun in test_distributed.

#include <catch2/catch.hpp>
#include <algorithm>
#include <atomic>
#include <random>
#include <string>
#include <vector>

#include "RandomDesign.h"
#include "planner/DropPlannerBackend.h"
#include "tools/FeatureModule.h"

using cairn::geometry::Cell;
using namespace cairn::planner;

namespace {

const DropPlannerBackend& loadedDropPlanner() {
  using Entry = const DropPlannerBackend* (*)();
  static const DropPlannerBackend& table = *reinterpret_cast<Entry>(
      cairn::tools::openModuleEntryAt("drop planning", CAIRN_DROPS_MODULE_PATH, kDropPlannerEntry,
                                      false))();
  return table;
}

RobotModel robotFor(unsigned variant) {
  RobotModel m = defaultRobotModel();
  m.gripper = variant & 1 ? GripperMode::Planar : GripperMode::Overhead;
  m.turning = variant & 2 ? TurningModel::Dubins : TurningModel::ReedsShepp;
  return m;
}

void requireSamePoses(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].x == b[i].x);
    CHECK(a[i].y == b[i].y);
    CHECK(a[i].yaw == b[i].yaw);
  }
}

}  // namespace

TEST_CASE("the loaded drop planner is the linked one: same table layout, same plans") {
  const DropPlannerBackend& loaded = loadedDropPlanner();
  const DropPlannerBackend& linked = omplDropPlanner();
  REQUIRE(loaded.abi == dropPlannerAbi());
  REQUIRE(&loaded != &linked);  // really another copy of the code, from the module
  const std::atomic<bool> noInterrupt{false};

  // Random designs (holes and ragged rows included), a random part of each placed, drops into
  // its other cells, under both grippers and both turning models.
  std::mt19937 rng(20261224);
  int compared = 0, succeeded = 0;
  for (int design = 0; design < 12; ++design) {
    const auto shape = cairn::test::randomDesign(rng, 4 + design);
    std::vector<Cell> cells = shape.cells();
    std::shuffle(cells.begin(), cells.end(), rng);
    const std::size_t placedCount = 1 + rng() % (cells.size() - 1);
    DropRequest request;
    request.placed.assign(cells.begin(), cells.begin() + static_cast<long>(placedCount));
    request.site = cells[placedCount + rng() % (cells.size() - placedCount)];
    request.seed = static_cast<unsigned>(rng());
    // Enough for every drop that succeeds here; a drop that runs out (no-approach) is compared
    // by its failure alone, since where the clock stops it depends on the machine.
    request.timeBudgetSeconds = 0.5;
    const RobotModel robot = robotFor(static_cast<unsigned>(design));
    INFO("design " << design << ", site " << toString(request.site));

    const DropResult a = linked.plan(robot, request, noInterrupt);
    const DropResult b = loaded.plan(robot, request, noInterrupt);
    ++compared;
    REQUIRE(a.failure == b.failure);
    CHECK(a.ok == b.ok);
    if (a.failure == DropFailure::NoApproach) continue;
    CHECK(a.reason == b.reason);
    CHECK(a.pathLength == b.pathLength);
    CHECK(a.denseRecheckPassed == b.denseRecheckPassed);
    CHECK(a.recheckedStates == b.recheckedStates);
    CHECK(a.validDropPoses == b.validDropPoses);
    CHECK(a.attempts == b.attempts);
    requireSamePoses(a.waypoints, b.waypoints);
    if (a.ok) {
      ++succeeded;
      requireSamePoses(linked.samplePath(robot, a.waypoints, 0.05),
                       loaded.samplePath(robot, b.waypoints, 0.05));
    }
  }
  CHECK(compared == 12);
  CHECK(succeeded >= 6);  // the comparison covered real paths, not only failures
}

TEST_CASE("the loaded drop planner polls the interrupt flag its caller hands it") {
  DropRequest request;
  request.placed = {{0, 0}};
  request.site = {1, 0};
  request.timeBudgetSeconds = 0.3;
  const std::atomic<bool> calm{false}, interrupted{true};
  CHECK(loadedDropPlanner().plan(defaultRobotModel(), request, calm).ok);
  // Every restart ends before its first iteration: no path within the budget.
  CHECK(loadedDropPlanner().plan(defaultRobotModel(), request, interrupted).failure ==
        DropFailure::NoApproach);
}

TEST_CASE("a missing module or entry point is refused with a message naming it") {
  using cairn::tools::ModuleUnavailable;
  using cairn::tools::openModuleEntryAt;
  CHECK_THROWS_AS(openModuleEntryAt("drop planning", "/nonexistent/cairn-drops.so",
                                    kDropPlannerEntry, false),
                  ModuleUnavailable);
  CHECK_THROWS_WITH(openModuleEntryAt("drop planning", "/nonexistent/cairn-drops.so",
                                      kDropPlannerEntry, false),
                    "drop planning needs cairn's module, which could not be loaded: "
                    "/nonexistent/cairn-drops.so (no such file)");
  CHECK_THROWS_WITH(
      openModuleEntryAt("drop planning", CAIRN_DROPS_MODULE_PATH, "no_such_entry", false),
      Catch::Contains("has no entry point no_such_entry"));
  // Looked for only beside this program and in the install tree's folder relative to it.
  const std::vector<std::string> dirs = cairn::tools::moduleDirectories();
  REQUIRE(dirs.size() == 2);
  CHECK(dirs[0].front() == '/');
  CHECK(dirs[1] == dirs[0] + "/" CAIRN_MODULE_DIR);
}
