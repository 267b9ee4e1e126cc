// The only translation unit that includes OMPL (it is slow to compile; see DropPlanner.h): the
// drop planner and the curve sampling that draws its paths (samplePath), as the table of
// planner/DropPlannerBackend.h, which a program links in or loads from the module cairn_drops.
#include "planner/DropPlannerBackend.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "planner/FootprintChecker.h"

namespace cairn::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Eigen::Vector2d;
using geometry::Cell;

namespace {

constexpr double kPi = 3.14159265358979323846;
// Termination-condition checks (about one per RRTConnect iteration) per restart.
constexpr long kIterationsPerAttempt = 400;
// How many cells before the site, along the free route, a drop into a corridor starts.
constexpr std::size_t kRouteLead = 3;

// The rotation of a held square away from the grid: squares repeat every 90 degrees.
double gridRotationError(double yaw) {
  const double q = kPi / 2;
  double r = std::fmod(yaw, q);
  if (r < 0) r += q;
  return std::min(r, q - r);
}

// Into [-pi, pi), the range OMPL's SO(2) bounds accept: std::remainder alone leaves pi at pi,
// and a pose facing west (a drop pose, a start east of the structure) would fail the bounds.
double normaliseAngle(double a) {
  const double r = std::remainder(a, 2 * kPi);
  return r >= kPi ? r - 2 * kPi : r;
}

Pose toPose(const ob::State* s) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  return {se2->getX(), se2->getY(), se2->getYaw()};
}

void setPose(ob::State* s, const Pose& p) {
  auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  se2->setXY(p.x, p.y);
  se2->setYaw(normaliseAngle(p.yaw));
}

// Uniform SE(2) sampling with its own seeded RNG, so that a request's seed alone fixes the
// samples (OMPL's default samplers draw their seeds from a process-wide sequence).
class SeededSe2Sampler : public ob::StateSampler {
 public:
  SeededSe2Sampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::StateSampler(space) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* s) override {
    const auto& b = space_->as<ob::SE2StateSpace>()->getBounds();
    setPose(s, {rng_.uniformReal(b.low[0], b.high[0]), rng_.uniformReal(b.low[1], b.high[1]),
                rng_.uniformReal(-kPi, kPi)});
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double distance) override {
    const Pose n = toPose(near);
    setPose(s, {n.x + rng_.uniformReal(-distance, distance),
                n.y + rng_.uniformReal(-distance, distance),
                n.yaw + rng_.uniformReal(-distance, distance)});
    space_->enforceBounds(s);
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double stdDev) override {
    const Pose m = toPose(mean);
    setPose(s,
            {rng_.gaussian(m.x, stdDev), rng_.gaussian(m.y, stdDev), rng_.gaussian(m.yaw, stdDev)});
    space_->enforceBounds(s);
  }
};

class FootprintValidity : public ob::StateValidityChecker {
 public:
  FootprintValidity(const ob::SpaceInformationPtr& si, const FootprintChecker& checker)
      : ob::StateValidityChecker(si), checker_(checker) {}
  bool isValid(const ob::State* s) const override {
    // Reeds-Shepp and Dubins interpolation can leave the box; outside it nothing is modelled.
    return si_->satisfiesBounds(s) && checker_.isValid(toPose(s));
  }

 private:
  const FootprintChecker& checker_;
};

// Visits the states at arc lengths k * len / n, k = first..n, along the turning model's curve
// from s1 to s2 (n = ceil(len / spacing)), until `visit` returns false; returns whether all were
// visited. The curve is computed once: OMPL's plain interpolate() recomputes it per call, which
// dominated planning time.
template <class Visit>
bool alongCurve(const ob::StateSpace& space, const ob::State* s1, const ob::State* s2,
                double spacing, int first, ob::State* tmp, Visit visit) {
  const int n = std::max(1, static_cast<int>(std::ceil(space.distance(s1, s2) / spacing)));
  const auto* rs = dynamic_cast<const ob::ReedsSheppStateSpace*>(&space);
  const auto* dubins = dynamic_cast<const ob::DubinsStateSpace*>(&space);
  ob::ReedsSheppStateSpace::ReedsSheppPath rsPath;
  ob::DubinsStateSpace::DubinsPath dubinsPath;
  bool firstTime = true;
  for (int k = first; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    if (rs)
      rs->interpolate(s1, s2, t, firstTime, rsPath, tmp);
    else if (dubins)
      dubins->interpolate(s1, s2, t, firstTime, dubinsPath, tmp);
    else
      space.interpolate(s1, s2, t, tmp);
    if (!visit(tmp)) return false;
  }
  return true;
}

// Checks a motion at fixed arc-length spacing along the turning model's curve. OMPL's default
// validator spaces its checks by the component-wise (x, y) and angle distances, which understate
// the length of a Reeds-Shepp or Dubins curve with loops or cusps.
class ArcLengthMotionValidator : public ob::MotionValidator {
 public:
  ArcLengthMotionValidator(const ob::SpaceInformationPtr& si, double spacing)
      : ob::MotionValidator(si), spacing_(spacing) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    std::pair<ob::State*, double> unused{nullptr, 0};
    return checkMotion(s1, s2, unused);
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& lastValid) const override {
    const ob::StateSpace& space = *si_->getStateSpace();
    ob::State* tmp = si_->allocState();
    const bool ok = alongCurve(space, s1, s2, spacing_, 1, tmp,
                               [&](const ob::State* st) { return si_->isValid(st); });
    if (!ok && lastValid.first) {
      // Walk again to the last valid state (rare: only planners that extend partially ask).
      double lastT = 0;
      const int n = std::max(1, static_cast<int>(std::ceil(space.distance(s1, s2) / spacing_)));
      int k = 0;
      alongCurve(space, s1, s2, spacing_, 1, tmp, [&](const ob::State* st) {
        if (!si_->isValid(st)) return false;
        lastT = static_cast<double>(++k) / n;
        return true;
      });
      lastValid.second = lastT;
      space.interpolate(s1, s2, lastT, lastValid.first);
    }
    si_->freeState(tmp);
    if (ok)
      ++valid_;
    else
      ++invalid_;
    return ok;
  }

 private:
  double spacing_;
};

// Drop poses: the held block centre within capturePosition of the site centre, its rotation
// from the grid within captureRotationDeg (any of the four approach headings).
class DropGoal : public ob::GoalSampleableRegion {
 public:
  DropGoal(const ob::SpaceInformationPtr& si, const FootprintChecker& checker, Vector2d site,
           std::uint_fast32_t seed)
      : ob::GoalSampleableRegion(si),
        checker_(checker),
        site_(site),
        positionTolerance_(checker.model().capturePosition),
        rotationTolerance_(checker.model().captureRotationDeg * kPi / 180) {
    rng_.setLocalSeed(seed);
    setThreshold(0.0);
  }

  double distanceGoal(const ob::State* s) const override {
    const Pose p = toPose(s);
    const double d = (checker_.heldCentre(p) - site_).norm();
    return std::max(0.0, d - positionTolerance_) +
           std::max(0.0, gridRotationError(p.yaw) - rotationTolerance_);
  }
  bool isSatisfied(const ob::State* s, double* distance) const override {
    const double d = distanceGoal(s);
    if (distance) *distance = d;
    return d <= 1e-12;
  }
  // Uniform over the region; tries up to 64 samples for a valid one (most drop poses near a
  // structure collide, and OMPL's goal sampling would otherwise spend the planner's iteration
  // budget on them). May return an invalid state, which the planner skips.
  void sampleGoal(ob::State* s) const override {
    for (int tries = 0; tries < 64; ++tries) {
      const double yaw = rng_.uniformInt(0, 3) * (kPi / 2) +
                         rng_.uniformReal(-rotationTolerance_, rotationTolerance_);
      const double r = positionTolerance_ * std::sqrt(rng_.uniform01());
      const double a = rng_.uniformReal(-kPi, kPi);
      setPose(s, checker_.poseForHeld(site_ + r * Vector2d(std::cos(a), std::sin(a)), yaw));
      if (si_->isValid(s)) return;
    }
  }
  unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned>::max(); }

 private:
  const FootprintChecker& checker_;
  Vector2d site_;
  double positionTolerance_;
  double rotationTolerance_;
  mutable ompl::RNG rng_;
};

// The fixed grid of drop poses the clearance pre-check tries: 4 headings x 5 rotations x
// (centre + 3 rings of 12) offsets = 740 poses spanning the capture tolerance.
std::vector<Pose> dropPoseGrid(const FootprintChecker& checker, Vector2d site) {
  const RobotModel& m = checker.model();
  const double rot = m.captureRotationDeg * kPi / 180;
  std::vector<Vector2d> offsets{{0, 0}};
  for (int ring = 1; ring <= 3; ++ring)
    for (int k = 0; k < 12; ++k) {
      const double a = k * kPi / 6;
      offsets.push_back(m.capturePosition * ring / 3.0 * Vector2d(std::cos(a), std::sin(a)));
    }
  std::vector<Pose> poses;
  for (int h = 0; h < 4; ++h)
    for (int j = -2; j <= 2; ++j)
      for (const Vector2d& o : offsets)
        poses.push_back(checker.poseForHeld(site + o, h * kPi / 2 + j * rot / 2));
  return poses;
}

void quietOmpl() {
  // OMPL's console handler writes informational messages to stdout, which --json reserves, and
  // warns on stderr for every invalid goal sample, which is routine here (most sampled drop poses
  // near a structure collide). Errors still reach stderr.
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
}

// Whether the lattice cells strictly between `from` (a start candidate level with the site) and
// the site are all free: then the approach is a straight drive, as on every site of a convex
// structure.
bool straightApproach(const std::vector<Cell>& placed, const Pose& from, Cell site) {
  const int dx = from.x < site.x - 0.5 ? -1 : from.x > site.x + 0.5 ? 1 : 0;
  const int dy = from.y < site.y - 0.5 ? -1 : from.y > site.y + 0.5 ? 1 : 0;
  const int steps =
      static_cast<int>(std::floor(std::max(std::abs(from.x - site.x), std::abs(from.y - site.y))));
  for (int k = 1; k <= steps; ++k) {
    const Cell c{site.x + k * dx, site.y + k * dy};
    if (std::find(placed.begin(), placed.end(), c) != placed.end()) return false;
  }
  return true;
}

// A site deep in a corridor (a spiral built from its outer end, a comb's tooth) has no straight
// approach from outside the structure, and a sampling planner given the whole maze from the
// bounding box spends its budget without finding the way. The robot does not come from there: it
// follows the perimeter to the site (SPEC §5), so its drop starts a few steps before the site on
// the shortest route from outside the structure. The route is one of w x w windows of free cells
// (w the robot's passage width rounded up, as SPEC §2's clearance judges a design), so that a
// door narrower than the robot is never passed; the last few steps are the planner's to find.
// Returns the windows' centres, nearest the site first (the windows holding the site excluded);
// empty when no window route reaches the site from outside.
std::vector<Vector2d> freeRouteToSite(const std::vector<Cell>& placed, Cell site,
                                      const geometry::Box& box, int margin, int w) {
  const int x0 = box.minX - margin, y0 = box.minY - margin;
  const int cw = box.maxX - box.minX + 1 + 2 * margin, ch = box.maxY - box.minY + 1 + 2 * margin;
  const auto cellAt = [&](int x, int y) {
    return static_cast<std::size_t>((y - y0) * cw + (x - x0));
  };
  std::vector<char> blocked(static_cast<std::size_t>(cw) * ch, 0);
  for (Cell c : placed) blocked[cellAt(c.x, c.y)] = 1;
  // Windows by their south-west cell, over the positions that fit in the grown box.
  const int ww = cw - w + 1, wh = ch - w + 1;
  if (ww <= 0 || wh <= 0) return {};
  const auto free = [&](int x, int y) {
    for (int j = 0; j < w; ++j)
      for (int i = 0; i < w; ++i)
        if (blocked[cellAt(x + i, y + j)]) return false;
    return true;
  };
  const auto windowAt = [&](int x, int y) {
    return static_cast<std::size_t>((y - y0) * ww + (x - x0));
  };
  std::vector<int> parent(static_cast<std::size_t>(ww) * wh, -1);
  std::vector<Cell> queue;
  for (int y = site.y - w + 1; y <= site.y; ++y)
    for (int x = site.x - w + 1; x <= site.x; ++x)
      if (x >= x0 && y >= y0 && x < x0 + ww && y < y0 + wh && free(x, y)) {
        parent[windowAt(x, y)] = -2;  // a window holding the site: where the route ends
        queue.push_back({x, y});
      }
  const Cell steps[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  const double half = (w - 1) / 2.0;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Cell c = queue[head];
    if (c.x == x0 || c.y == y0 || c.x == x0 + ww - 1 || c.y == y0 + wh - 1) {
      std::vector<Vector2d> route;
      for (int i = static_cast<int>(windowAt(c.x, c.y)); parent[i] != -2; i = parent[i])
        route.emplace_back(x0 + i % ww + half, y0 + i / ww + half);
      std::reverse(route.begin(), route.end());
      return route;
    }
    for (const Cell d : steps) {
      const Cell n{c.x + d.x, c.y + d.y};
      if (n.x < x0 || n.y < y0 || n.x >= x0 + ww || n.y >= y0 + wh) continue;
      if (parent[windowAt(n.x, n.y)] != -1 || !free(n.x, n.y)) continue;
      parent[windowAt(n.x, n.y)] = static_cast<int>(windowAt(c.x, c.y));
      queue.push_back(n);
    }
  }
  return {};
}

// DropPlanner::plan (DropPlanner.h), polling `interrupt` between iterations.
DropResult planDrop(const RobotModel& model, const DropRequest& req,
                    const std::atomic<bool>& interrupt) {
  quietOmpl();
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  if (std::find(req.placed.begin(), req.placed.end(), req.site) != req.placed.end())
    throw std::invalid_argument("drop site " + geometry::toString(req.site) +
                                " already holds a block");
  DropResult result;
  const auto fail = [&](DropFailure f, std::string why) {
    result.ok = false;
    result.failure = f;
    result.reason = std::move(why);
    result.planningSeconds = elapsed();
    return result;
  };

  // Planning checks the shapes grown by `planningMargin` at states `spacing` apart along the
  // curve. Between two checked states every point of the shapes lies within spacing / 2 of arc
  // length of a checked state; at distance at most r from the base centre it moves at most
  // ds (1 + r / turningRadius) per arc length ds, since curvature is at most 1 / turningRadius.
  // With spacing = 2 margin / (1 + r / turningRadius) it moves at most `margin`, so the exact
  // shapes never touch a block anywhere on the path. The dense re-check then tests the exact
  // shapes independently.
  const FootprintChecker checker(model, req.placed, req.planningMargin);
  const FootprintChecker exact(model, req.placed);
  const double spacing = req.planningMargin > 0
                             ? 2 * req.planningMargin / (1 + checker.reach() / model.turningRadius)
                             : req.recheckResolution;
  const Vector2d site(req.site.x, req.site.y);
  geometry::Box box;
  for (Cell c : req.placed) box.include(c);
  box.include(req.site);

  // The state space: SE(2) with the model's curves, bounded by the grown bounding box.
  std::shared_ptr<ob::SE2StateSpace> space;
  if (model.turning == TurningModel::ReedsShepp)
    space = std::make_shared<ob::ReedsSheppStateSpace>(model.turningRadius);
  else
    space = std::make_shared<ob::DubinsStateSpace>(model.turningRadius, false);
  ob::RealVectorBounds bounds(2);
  const double grow = 0.5 + req.boundsMargin;
  bounds.setLow(0, box.minX - grow);
  bounds.setHigh(0, box.maxX + grow);
  bounds.setLow(1, box.minY - grow);
  bounds.setHigh(1, box.maxY + grow);
  space->setBounds(bounds);
  auto samplerSeed = std::make_shared<std::atomic<std::uint_fast32_t>>(req.seed * 2654435761u + 1);
  space->setStateSamplerAllocator([samplerSeed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSe2Sampler>(s, (*samplerSeed)++);
  });

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<FootprintValidity>(si, checker));
  si->setMotionValidator(std::make_shared<ArcLengthMotionValidator>(si, spacing));
  si->setup();
  const auto valid = [&](const Pose& p) {
    ob::ScopedState<> s(space);
    setPose(s.get(), p);
    return si->isValid(s.get());
  };

  // Clearance: is any drop pose valid at all (with the planning margin)? Planning cannot
  // succeed otherwise.
  int heldFree = 0;
  for (const Pose& p : dropPoseGrid(checker, site)) {
    if (valid(p)) ++result.validDropPoses;
    if (checker.heldFree(p)) ++heldFree;
  }
  if (result.validDropPoses == 0) {
    const std::string where = "site " + geometry::toString(req.site);
    if (model.gripper == GripperMode::Planar && heldFree == 0)
      return fail(DropFailure::NoClearance,
                  "no clearance at " + where +
                      ": in planar mode the held block overlaps placed blocks at every drop pose "
                      "within the capture tolerance");
    return fail(DropFailure::NoClearance,
                "no clearance at " + where +
                    ": the robot's base collides with placed blocks at every drop pose within "
                    "the capture tolerance");
  }

  // Start pose: given, or the nearest free pose level with the site outside the grown box.
  Pose start;
  if (req.start) {
    start = *req.start;
    if (!valid(start)) return fail(DropFailure::NoStart, "the given start pose collides");
  } else {
    const double off = 0.5 + req.startClearance;
    std::vector<Pose> candidates{{site.x(), box.minY - off, kPi / 2},
                                 {box.minX - off, site.y(), 0},
                                 {site.x(), box.maxY + off, -kPi / 2},
                                 {box.maxX + off, site.y(), kPi}};
    std::stable_sort(candidates.begin(), candidates.end(), [&](const Pose& a, const Pose& b) {
      return std::hypot(a.x - site.x(), a.y - site.y()) <
             std::hypot(b.x - site.x(), b.y - site.y());
    });
    const auto it = std::find_if(candidates.begin(), candidates.end(), valid);
    if (it == candidates.end())
      return fail(DropFailure::NoStart, "no free start pose around the structure");
    start = *it;
    if (!straightApproach(req.placed, start, req.site)) {
      // On the route, kRouteLead windows back from the site (or nearer where the route is
      // shorter), facing along it toward the site; shifted half a cell sideways where the
      // window's centre leaves the base too little room.
      const int w = std::max(1, static_cast<int>(std::ceil(passageWidth(model) - 1e-9)));
      const std::vector<Vector2d> route =
          freeRouteToSite(req.placed, req.site, box, static_cast<int>(std::ceil(off)) + w, w);
      bool found = false;
      for (std::size_t lead : {kRouteLead, kRouteLead + 1, kRouteLead - 1, kRouteLead + 2}) {
        if (found || lead == 0 || lead > route.size()) continue;
        const Vector2d c = route[lead - 1];
        const Vector2d toward = lead >= 2 ? route[lead - 2] : site;
        const double yaw = std::atan2(toward.y() - c.y(), toward.x() - c.x());
        for (const double side : {0.0, 0.5, -0.5}) {
          const Pose p{c.x() - side * std::sin(yaw), c.y() + side * std::cos(yaw), yaw};
          if (valid(p)) {
            start = p;
            found = true;
            break;
          }
        }
      }
    }
  }

  // RRTConnect's time to a solution is heavy-tailed when the goal region is thin (planar mode:
  // few drop poses are free), so it runs in restarts of a fixed number of iterations, each with
  // fresh seeds derived from the request's. Counting iterations, not seconds, keeps the
  // outcome independent of the machine; the time budget only bounds the whole call.
  ob::ScopedState<> startState(space);
  setPose(startState.get(), start);
  ob::ProblemDefinitionPtr solved;
  int attempts = 0;
  while (!solved && elapsed() < req.timeBudgetSeconds) {
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->addStartState(startState);
    const std::uint_fast32_t goalSeed = (req.seed * 40503u + 7) ^ (attempts * 2246822519u);
    pdef->setGoal(std::make_shared<DropGoal>(si, checker, site, goalSeed));
    auto planner = std::make_shared<og::RRTConnect>(si);
    planner->setProblemDefinition(pdef);
    // OMPL's default nearest neighbours (GNAT) draw pivots from the process-wide RNG, but that
    // changes only the tree's layout: the nearest neighbour, hence the path, is the same (up to
    // exact distance ties). Linear search gave identical paths, 2-3x slower.
    planner->setup();
    long checks = 0;
    const ob::PlannerTerminationCondition ptc([&] {
      return ++checks > kIterationsPerAttempt || elapsed() >= req.timeBudgetSeconds ||
             interrupt.load(std::memory_order_relaxed);
    });
    ++attempts;
    if (planner->solve(ptc) == ob::PlannerStatus::EXACT_SOLUTION) solved = pdef;
  }
  result.attempts = attempts;
  if (!solved) {
    std::ostringstream why;
    why << "no collision-free approach to site " << geometry::toString(req.site) << " found within "
        << req.timeBudgetSeconds << " s (" << attempts << " attempts; " << result.validDropPoses
        << " of 740 sampled drop poses are free)";
    return fail(DropFailure::NoApproach, why.str());
  }
  const auto goal = std::static_pointer_cast<DropGoal>(solved->getGoal());

  // Simplification, deterministic: from each kept state jump to the farthest later state the
  // turning model's curve reaches without collision (OMPL's PathSimplifier draws from the
  // process-wide RNG, which would break repeatability).
  const auto& raw = *solved->getSolutionPath()->as<og::PathGeometric>();
  std::vector<const ob::State*> kept{raw.getState(0)};
  for (std::size_t i = 0; i + 1 < raw.getStateCount();) {
    std::size_t j = raw.getStateCount() - 1;
    while (j > i + 1 && !si->checkMotion(raw.getState(i), raw.getState(j))) --j;
    kept.push_back(raw.getState(j));
    i = j;
  }

  // Dense re-check of the simplified path, independent of OMPL's motion validator.
  bool denseOk = true;
  ob::ScopedState<> tmp(space);
  for (std::size_t k = 0; k + 1 < kept.size(); ++k) {
    result.pathLength += space->distance(kept[k], kept[k + 1]);
    alongCurve(*space, kept[k], kept[k + 1], req.recheckResolution, 0, tmp.get(),
               [&](const ob::State* st) {
                 ++result.recheckedStates;
                 if (!space->satisfiesBounds(st) || !exact.isValid(toPose(st))) denseOk = false;
                 return true;  // count every state, even after a failure
               });
  }
  if (!goal->isSatisfied(kept.back(), nullptr)) denseOk = false;
  for (const ob::State* s : kept) result.waypoints.push_back(toPose(s));
  result.denseRecheckPassed = denseOk;
  if (!denseOk)
    return fail(DropFailure::RecheckFailed, "the simplified path to site " +
                                                geometry::toString(req.site) +
                                                " failed the dense re-check");
  result.ok = true;
  result.planningSeconds = elapsed();
  return result;
}

std::vector<Pose> sampleCurve(const RobotModel& robot, const std::vector<Pose>& waypoints,
                              double spacing) {
  std::unique_ptr<ob::SE2StateSpace> space;
  if (robot.turning == TurningModel::Dubins)
    space = std::make_unique<ob::DubinsStateSpace>(robot.turningRadius);
  else
    space = std::make_unique<ob::ReedsSheppStateSpace>(robot.turningRadius);
  std::vector<Pose> out;
  if (waypoints.empty()) return out;
  out.push_back(waypoints.front());
  ob::State* from = space->allocState();
  ob::State* to = space->allocState();
  ob::State* at = space->allocState();
  auto set = [](ob::State* s, const Pose& p) {
    auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    se2->setXY(p.x, p.y);
    se2->setYaw(p.yaw);
  };
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    set(from, waypoints[i - 1]);
    set(to, waypoints[i]);
    const double length = space->distance(from, to);
    const int steps = std::max(1, static_cast<int>(std::ceil(length / spacing)));
    for (int k = 1; k <= steps; ++k) {
      space->interpolate(from, to, static_cast<double>(k) / steps, at);
      const auto* se2 = at->as<ob::SE2StateSpace::StateType>();
      out.push_back({se2->getX(), se2->getY(), se2->getYaw()});
    }
  }
  space->freeState(from);
  space->freeState(to);
  space->freeState(at);
  return out;
}

}  // namespace

const DropPlannerBackend& omplDropPlanner() {
  static constexpr DropPlannerBackend kTable{dropPlannerAbi(), &planDrop, &sampleCurve};
  return kTable;
}

}  // namespace cairn::planner
