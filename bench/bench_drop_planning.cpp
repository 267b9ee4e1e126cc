// Planning all drops of the 10 x 10 square (shapes/paper/square-10.shape, the
// marker at a corner) with the default robot, under the `row` schedule for one robot. Target:
// at most 10 s on this machine.
//
// The peer, in the same process: for the same drops, the straight line from each start pose to
// the planned drop pose (position and heading interpolated linearly), checked with the same
// exact footprint test every 0.01 blocks, as the dense re-check does. It shows what planning
// costs over merely checking a path of that length, and how many drops a planner that drives
// straight would have got (it ignores the turning model, so it is no plan, only a yardstick).
//
//   bench_drop_planning [SHAPE] [SEED]    (default shapes/paper/square-10.shape, seed 1)

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "geometry/ShapeParser.h"
#include "planner/BuildPlan.h"
#include "planner/FootprintChecker.h"
#include "verifier/RuleSet.h"

using namespace cairn;

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Straight-line check of one drop: true when every pose on it is free.
bool straightLineFree(const planner::RobotModel& robot, const planner::PlannedDrop& d) {
  const planner::FootprintChecker checker(robot, d.structure);
  const planner::Pose a = d.result.waypoints.front(), b = d.result.waypoints.back();
  double dyaw = std::remainder(b.yaw - a.yaw, 2 * M_PI);
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int steps = std::max(1, static_cast<int>(std::ceil(length / 0.01)));
  for (int k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    if (!checker.isValid({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.yaw + t * dyaw}))
      return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  // The source tree from this file's path (CMake passes it absolute), so the bench runs from
  // any directory.
  const std::string here = __FILE__;
  const std::string root = here.substr(0, here.rfind("bench/"));
  const std::string file = argc > 1 && *argv[1] ? argv[1] : root + "shapes/paper/square-10.shape";
  const unsigned seed = argc > 2 ? static_cast<unsigned>(std::stoul(argv[2])) : 1u;
  const geometry::ShapeMap design = geometry::readShapeFile(file);
  const auto rules = verifier::ruleSetNamed("row").make(design, "");

  auto t0 = std::chrono::steady_clock::now();
  const planner::Schedule schedule = planner::scheduleRounds(design, *rules, "row", {});
  const double scheduleSeconds = seconds(t0);

  for (const planner::GripperMode mode :
       {planner::GripperMode::Overhead, planner::GripperMode::Planar}) {
    planner::RobotModel robot = planner::defaultRobotModel();
    robot.gripper = mode;
    planner::DropOptions options;
    options.seed = seed;
    t0 = std::chrono::steady_clock::now();
    const auto drops = planner::planDrops(design, schedule.rounds, robot, options);
    const double planSeconds = seconds(t0);
    std::size_t ok = 0;
    double slowest = 0, length = 0;
    for (const auto& d : drops) {
      ok += d.result.ok ? 1 : 0;
      slowest = std::max(slowest, d.result.planningSeconds);
      length += d.result.pathLength;
    }
    t0 = std::chrono::steady_clock::now();
    std::size_t straight = 0;
    for (const auto& d : drops)
      if (d.result.ok && straightLineFree(robot, d)) ++straight;
    const double peerSeconds = seconds(t0);
    std::printf(
        "%s: %zu cells, %zu rounds (row schedule %.3f s); %s gripper: %zu/%zu drops planned in "
        "%.3f s (slowest %.3f s, mean path %.2f blocks)\n",
        file.c_str(), design.size(), schedule.rounds.size(), scheduleSeconds,
        toString(mode).c_str(), ok, drops.size(), planSeconds, slowest,
        drops.empty() ? 0.0 : length / drops.size());
    std::printf(
        "  peer: straight-line check of the same drops %.3f s (%zu/%zu free); ratio planned / "
        "straight-line %.1f\n",
        peerSeconds, straight, drops.size(), peerSeconds > 0 ? planSeconds / peerSeconds : 0.0);
  }
  return 0;
}
