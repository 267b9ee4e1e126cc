#include "planner/BuildPlan.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

#include "verifier/Interrupt.h"

namespace cairn::planner {

bool BuildPlan::ok() const {
  return schedule.complete &&
         std::all_of(drops.begin(), drops.end(), [](const PlannedDrop& d) { return d.result.ok; });
}

std::string_view toString(PlanOutcome o) {
  switch (o) {
    case PlanOutcome::Ok:
      return "ok";
    case PlanOutcome::Failed:
      return "failed";
    case PlanOutcome::OutOfBudget:
      return "out-of-budget";
  }
  return "";
}

PlanOutcome BuildPlan::outcome() const {
  if (ok()) return PlanOutcome::Ok;
  if (!schedule.complete) return schedule.provenImpossible ? PlanOutcome::Failed : PlanOutcome::OutOfBudget;
  for (const PlannedDrop& d : drops)
    if (!d.result.ok && d.result.failure != DropFailure::NoApproach) return PlanOutcome::Failed;
  return PlanOutcome::OutOfBudget;
}

std::vector<const PlannedDrop*> BuildPlan::failedDrops() const {
  std::vector<const PlannedDrop*> out;
  for (const PlannedDrop& d : drops)
    if (!d.result.ok) out.push_back(&d);
  return out;
}

namespace {

// Drops planned so far, by (structure, site): the drop-aware search and the final plan ask for
// the same drops.
class DropCache {
 public:
  DropCache(const geometry::ShapeMap& design, const RobotModel& robot, const DropOptions& o)
      : design_(design), planner_(robot), options_(o) {}

  const DropResult& plan(const std::vector<geometry::Cell>& structure, geometry::Cell site) {
    auto key = std::make_pair(structure, site);
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
    DropRequest request;
    request.placed = structure;
    request.site = site;
    request.seed = options_.seed + 7919u * static_cast<unsigned>(design_.indexOf(site)) +
                   104729u * static_cast<unsigned>(structure.size());
    request.timeBudgetSeconds = options_.timeBudgetSeconds;
    return cache_.emplace(std::move(key), planner_.plan(request)).first->second;
  }

  // The obstacles of `site` in a round: `placed` plus the round's other sites, row-major.
  static std::vector<geometry::Cell> structureFor(const std::vector<geometry::Cell>& placed,
                                                  const std::vector<geometry::Cell>& round,
                                                  geometry::Cell site) {
    std::vector<geometry::Cell> s = placed;
    for (const geometry::Cell other : round)
      if (other != site) s.push_back(other);
    std::sort(s.begin(), s.end(), geometry::rowMajorLess);
    return s;
  }

 private:
  const geometry::ShapeMap& design_;
  DropPlanner planner_;
  DropOptions options_;
  std::map<std::pair<std::vector<geometry::Cell>, geometry::Cell>, DropResult> cache_;
};

std::vector<PlannedDrop> planWith(DropCache& cache, const geometry::ShapeMap& design,
                                  const std::vector<std::vector<geometry::Cell>>& rounds,
                                  const RobotModel& robot, const DropOptions& options) {
  std::size_t total = 0;
  for (const auto& r : rounds) total += r.size();
  for (const auto& r : rounds)
    for (const geometry::Cell site : r)
      if (!design.contains(site) || site == geometry::Cell{0, 0})
        throw std::invalid_argument("planDrops: " + geometry::toString(site) +
                                    " is not a design site other than the marker");
  std::vector<PlannedDrop> drops;
  drops.reserve(total);
  std::vector<geometry::Cell> placed{{0, 0}};
  for (std::size_t r = 0; r < rounds.size(); ++r) {
    for (const geometry::Cell site : rounds[r]) {
      if (verifier::interruptRequested()) return drops;  // the caller discards a cut plan
      PlannedDrop d;
      d.site = site;
      d.round = r + 1;
      d.structure = DropCache::structureFor(placed, rounds[r], site);
      d.result = cache.plan(d.structure, site);
      d.curve = samplePath(robot, d.result.waypoints);
      drops.push_back(std::move(d));
      if (options.progress) options.progress(drops.size(), total);
    }
    placed.insert(placed.end(), rounds[r].begin(), rounds[r].end());
  }
  return drops;
}

}  // namespace

std::vector<PlannedDrop> planDrops(const geometry::ShapeMap& design,
                                   const std::vector<std::vector<geometry::Cell>>& rounds,
                                   const RobotModel& robot, const DropOptions& options) {
  DropCache cache(design, robot, options);
  return planWith(cache, design, rounds, robot, options);
}

BuildPlan planBuild(const geometry::ShapeMap& design, const verifier::RuleSet& rules,
                    std::string_view rulesName, const RobotModel& robot,
                    const BuildPlanOptions& options) {
  BuildPlan plan;
  plan.robot = robot;
  DropCache cache(design, robot, options.drops);
  const auto start = std::chrono::steady_clock::now();
  ScheduleOptions schedule = options.schedule;
  if (options.dropAware)
    schedule.roundFeasible = [&](const std::vector<geometry::Cell>& placed,
                                 const std::vector<geometry::Cell>& round) {
      if (verifier::interruptRequested()) return false;  // the caller discards the plan
      for (const geometry::Cell site : round)
        if (!cache.plan(DropCache::structureFor(placed, round, site), site).ok) return false;
      return true;
    };
  plan.schedule = scheduleRounds(design, rules, rulesName, schedule);
  plan.drops = planWith(cache, design, plan.schedule.rounds, robot, options.drops);
  plan.planningSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return plan;
}

}  // namespace cairn::planner
