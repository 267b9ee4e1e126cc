#pragma once
// A build plan: the schedule of rounds and, for every attachment, a gripper
// drop planned with DropPlanner.
//
// Which structure a drop is planned against: the blocks placed before its round plus every
// OTHER site of the same round. Collision-freedom is monotone in the set of obstacles (a path
// that avoids a superset avoids every subset), so a drop planned against this worst case stays
// collision-free whichever order the robots of the round take, including attaching last. The
// other robots of the round are not obstacles here: robot-robot avoidance is the simulator's
// business (SPEC §5), and the paper's robots pass each other on the perimeter.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "planner/ConstructionOrder.h"
#include "planner/DropPlanner.h"
#include "planner/RobotModel.h"
#include "verifier/RuleSet.h"

namespace cairn::planner {

struct PlannedDrop {
  geometry::Cell site;
  std::size_t round = 0;                  // 1-based
  std::vector<geometry::Cell> structure;  // the obstacles the drop was planned against, row-major
  DropResult result;
  // The drop path sampled along the turning model's curves (about every 0.05 blocks), for
  // drawing: the waypoints alone would be joined by straight lines that cut through blocks.
  std::vector<Pose> curve;
};

struct DropOptions {
  // A drop's seed: seed + 7919 * (row-major index of the site) + 104729 * (blocks in its
  // structure), so a drop is planned alike whichever search asked for it first.
  unsigned seed = 1;
  double timeBudgetSeconds = 1.0;
  // Called after each drop with (drops done, drops in all).
  std::function<void(std::size_t, std::size_t)> progress;
};

struct BuildPlanOptions {
  ScheduleOptions schedule;  // its roundFeasible is set by planBuild (see there)
  DropOptions drops;
  // When the rule-level schedule has a drop that cannot be planned, search for a schedule
  // whose every drop can (ScheduleOptions::roundFeasible).
  bool dropAware = true;
};

// What a plan amounts to. Failed: no plan exists for this robot, as far as cairn can tell: the
// exact search proved that no complete order exists, or a drop failed for a reason more time
// would not change (no drop pose clears the blocks, no free start, the re-check refused the
// path). OutOfBudget: no plan was found, but none was shown impossible either: the schedule
// search ran out of states or got stuck without an exact search behind it, or every failed drop
// found no path within its time budget (RRTConnect proves nothing when it gives up), so more
// states or --drop-time-budget may find one.
enum class PlanOutcome { Ok, Failed, OutOfBudget };
std::string_view toString(PlanOutcome o);  // "ok", "failed", "out-of-budget"

struct BuildPlan {
  Schedule schedule;
  RobotModel robot;
  std::vector<PlannedDrop> drops;  // in schedule order (round by round, row-major in a round)
  double planningSeconds = 0;      // all drops, wall time
  // The schedule is complete and every drop succeeded.
  bool ok() const;
  // Drops that failed, in order.
  std::vector<const PlannedDrop*> failedDrops() const;
  PlanOutcome outcome() const;
};

// Plans the drops of given rounds (each a set of marker-relative sites; the marker is placed
// before the first) against the worst-case structure described above. The rounds are not
// checked against any rule set: tests use this to plan orders a rule set would refuse.
// \pre the rounds' sites are distinct design cells other than the marker.
std::vector<PlannedDrop> planDrops(const geometry::ShapeMap& design,
                                   const std::vector<std::vector<geometry::Cell>>& rounds,
                                   const RobotModel& robot, const DropOptions& options);

// scheduleRounds, then planDrops for its rounds (also for the rounds of an incomplete schedule).
// With options.dropAware, the schedule's round check plans the round's drops (results are
// cached and reused for the final drops).
BuildPlan planBuild(const geometry::ShapeMap& design, const verifier::RuleSet& rules,
                    std::string_view rulesName, const RobotModel& robot,
                    const BuildPlanOptions& options);

}  // namespace cairn::planner
