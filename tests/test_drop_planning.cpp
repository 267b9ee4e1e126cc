// Drop planning: the robot model file, the exact footprint test, and
// OMPL-planned drops under fixed seeds. No assertion looks at wall-clock time.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "geometry/InputError.h"
#include "planner/DropPlanner.h"
#include "planner/FootprintChecker.h"
#include "planner/RobotModel.h"

using cairn::InputError;
using cairn::geometry::Cell;
using namespace cairn::planner;

namespace {

constexpr double kPi = 3.14159265358979323846;

OrientedBox square(double x, double y, double yaw = 0) {
  return {Eigen::Vector2d(x, y), yaw, Eigen::Vector2d(0.5, 0.5)};
}

std::string errorOf(const std::string& json) {
  try {
    parseRobotModel(json, "robot.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// The time budget of a drop that must succeed. The planner stops at its first path and its
// restarts are seeded, so a budget no loaded machine exhausts changes nothing but whether a slow
// machine fails the test: the default second did, on two shared cores.
constexpr double kPatientSeconds = 60;

RobotModel withMode(GripperMode g) {
  RobotModel m = defaultRobotModel();
  m.gripper = g;
  return m;
}

// The drop pose really is a drop pose: held block over the site within the capture tolerance.
void requireOverSite(const RobotModel& m, const DropResult& r, Cell site) {
  REQUIRE(r.waypoints.size() >= 2);
  const FootprintChecker checker(m, {});
  const Eigen::Vector2d held = checker.heldCentre(r.waypoints.back());
  CHECK((held - Eigen::Vector2d(site.x, site.y)).norm() <= m.capturePosition + 1e-9);
  double rot = std::fmod(std::abs(r.waypoints.back().yaw), kPi / 2);
  rot = std::min(rot, kPi / 2 - rot);
  CHECK(rot <= m.captureRotationDeg * kPi / 180 + 1e-9);
}

}  // namespace

TEST_CASE("separating-axis test against hand-computed cases") {
  // Axis-aligned: touching at x = 0.5 is a collision (closed sets), a 0.01 gap is not.
  CHECK(overlapsCell(square(1.0, 0.0), {0, 0}));
  CHECK_FALSE(overlapsCell(square(1.01, 0.0), {0, 0}));
  CHECK(overlapsCell(square(0.9, 0.2), {0, 0}));
  // Corner contact only: still contact.
  CHECK(overlapsCell(square(1.0, 1.0), {0, 0}));
  // Rotated 45 degrees: half-diagonal sqrt(2)/2 = 0.7071 along x, so 1.2 overlaps, 1.21 does not.
  CHECK(overlapsCell(square(1.2, 0.0, kPi / 4), {0, 0}));
  CHECK_FALSE(overlapsCell(square(1.21, 0.0, kPi / 4), {0, 0}));
  // Rotated 45 degrees at (1, 1): the axis-aligned hulls overlap (1.2071 > 1 on x and y) but
  // the diagonal axis separates (1.4142 > 0.5 + 0.7071).
  CHECK_FALSE(overlapsCell(square(1.0, 1.0, kPi / 4), {0, 0}));
  // A 1.6 x 1.5 base facing north: its front edge at y = 1.3 - 0.8 = 0.5 touches cell (0, 0).
  const OrientedBox base{Eigen::Vector2d(0, 1.3), kPi / 2, Eigen::Vector2d(0.8, 0.75)};
  CHECK(overlapsCell(base, {0, 0}));
  OrientedBox clear = base;
  clear.centre.y() = 1.31;
  CHECK_FALSE(overlapsCell(clear, {0, 0}));
  // Its side at x = 0.75 reaches into cell (1, 1) (x from 0.5), not cell (2, 1).
  CHECK(overlapsCell(base, {1, 1}));
  CHECK_FALSE(overlapsCell(base, {2, 1}));
}

TEST_CASE("footprint checker places the held block by the gripper offset") {
  const FootprintChecker checker(withMode(GripperMode::Planar), {{0, 0}});
  const Eigen::Vector2d held = checker.heldCentre({0, 0, 0});
  CHECK(held.x() == Approx(1.35));
  CHECK(held.y() == Approx(0.0).margin(1e-12));
  const Pose p = checker.poseForHeld(Eigen::Vector2d(0, 0), kPi / 2);
  CHECK(p.x == Approx(0.0).margin(1e-12));
  CHECK(p.y == Approx(-1.35));
  // Base south of the marker, held block on it: planar mode rejects, the base alone is free.
  CHECK(checker.baseFree(p));
  CHECK_FALSE(checker.heldFree(p));
  CHECK_FALSE(checker.isValid(p));
  const FootprintChecker overhead(withMode(GripperMode::Overhead), {{0, 0}});
  CHECK(overhead.isValid(p));
}

TEST_CASE("robot model JSON round trip") {
  const RobotModel def = defaultRobotModel();
  CHECK(parseRobotModel(toJson(def), "x.json") == def);
  RobotModel m = def;
  m.baseLength = 2.25;
  m.gripperForward = 1.7;  // the longer base still clears the site it drops into
  m.gripperLeft = -0.125;
  m.turning = TurningModel::Dubins;
  m.gripper = GripperMode::Planar;
  m.captureRotationDeg = 0;
  CHECK(parseRobotModel(toJson(m), "x.json") == m);
  // Missing keys keep the ER1 defaults.
  const RobotModel partial = parseRobotModel(R"({"base_width": 1.0})", "x.json");
  CHECK(partial.baseWidth == 1.0);
  CHECK(partial.baseLength == def.baseLength);
  CHECK(parseRobotModel("{}", "x.json") == def);

  const std::string path = "/tmp/cairn_robot_model_test.json";
  std::ofstream(path) << toJson(m);
  CHECK(readRobotModel(path) == m);
  std::remove(path.c_str());
}

TEST_CASE("robot model errors name the file and the key") {
  CHECK(errorOf(R"({"wheel": 1})") == "robot.json: unknown robot model key 'wheel'");
  CHECK(errorOf(R"({"base_width": -1})") ==
        "robot.json: robot model key 'base_width' must be in (0, 20], got -1");
  CHECK(errorOf(R"({"base_length": "long"})") ==
        "robot.json: robot model key 'base_length' must be a number");
  CHECK(errorOf(R"({"gripper_mode": "sideways"})") ==
        "robot.json: robot model key 'gripper_mode' must be \"overhead\" or \"planar\", got "
        "\"sideways\"");
  CHECK(errorOf(R"({"turning_model": 3})") ==
        "robot.json: robot model key 'turning_model' must be \"reeds-shepp\" or \"dubins\", got 3");
  CHECK(errorOf(R"({"gripper_offset": [1]})") ==
        "robot.json: robot model key 'gripper_offset' must be [forward, left]");
  CHECK(errorOf(R"({"capture_rotation_deg": 45})") ==
        "robot.json: robot model key 'capture_rotation_deg' must be in [0, 45)");
  CHECK(errorOf("[1, 2]") == "robot.json: robot model must be a JSON object");
  CHECK(errorOf("{\"base_width\": ").rfind("robot.json: robot model is not valid JSON: ", 0) == 0);
  try {
    readRobotModel("/nonexistent/robot.json");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "/nonexistent/robot.json: cannot open robot model file");
  }
}

TEST_CASE("a drop next to a single marker block succeeds and repeats under its seed") {
  for (GripperMode g : {GripperMode::Overhead, GripperMode::Planar}) {
    const RobotModel m = withMode(g);
    DropRequest req;
    req.placed = {{0, 0}};
    req.site = {1, 0};
    req.seed = 7;
    req.timeBudgetSeconds = kPatientSeconds;
    const DropResult r = DropPlanner(m).plan(req);
    INFO("mode " << toString(g) << ": " << r.reason);
    REQUIRE(r.ok);
    CHECK(r.failure == DropFailure::None);
    CHECK(r.reason.empty());
    CHECK(r.denseRecheckPassed);
    CHECK(r.recheckedStates > r.waypoints.size());
    CHECK(r.pathLength > 0);
    requireOverSite(m, r, req.site);
    // Every waypoint is collision-free by the exact checker too.
    const FootprintChecker checker(m, req.placed);
    for (const Pose& p : r.waypoints) CHECK(checker.isValid(p));

    const DropResult again = DropPlanner(m).plan(req);
    REQUIRE(again.ok);
    CHECK(again.pathLength == r.pathLength);
    REQUIRE(again.waypoints.size() == r.waypoints.size());
    for (std::size_t i = 0; i < r.waypoints.size(); ++i) {
      CHECK(again.waypoints[i].x == r.waypoints[i].x);
      CHECK(again.waypoints[i].yaw == r.waypoints[i].yaw);
    }
  }
}

TEST_CASE("a Dubins robot also reaches a site next to the marker") {
  RobotModel m = defaultRobotModel();
  m.turning = TurningModel::Dubins;
  DropRequest req;
  req.placed = {{0, 0}};
  req.site = {0, 1};
  req.seed = 3;
  req.timeBudgetSeconds = kPatientSeconds;
  const DropResult r = DropPlanner(m).plan(req);
  INFO(r.reason);
  REQUIRE(r.ok);
  CHECK(r.denseRecheckPassed);
  requireOverSite(m, r, req.site);
}

TEST_CASE("a site with blocks west and east has no clearance in planar mode") {
  DropRequest req;
  req.placed = {{-1, 0}, {1, 0}};
  req.site = {0, 0};
  const DropResult r = DropPlanner(withMode(GripperMode::Planar)).plan(req);
  CHECK_FALSE(r.ok);
  CHECK(r.failure == DropFailure::NoClearance);
  CHECK(r.validDropPoses == 0);
  CHECK(r.reason ==
        "no clearance at site (0, 0): in planar mode the held block overlaps placed blocks at "
        "every drop pose within the capture tolerance");
  CHECK(r.waypoints.empty());
}

TEST_CASE("the same site in overhead mode is reached from the south, the base clear of both") {
  // The gripper holds the block 1.35 ahead of the base centre and the base is 0.8 long in
  // front of it, so facing north over the site the base ends 0.05 short of the blocks' row: the
  // block passes over them and drops. The physical rule calls this site blocked (Fig. 2A): it
  // is conservative for overhead grippers, exact for planar ones.
  const RobotModel m = withMode(GripperMode::Overhead);
  DropRequest req;
  req.placed = {{-1, 0}, {1, 0}};
  req.site = {0, 0};
  req.seed = 11;
  req.timeBudgetSeconds = kPatientSeconds;
  const DropResult r = DropPlanner(m).plan(req);
  INFO(r.reason);
  REQUIRE(r.ok);
  CHECK(r.denseRecheckPassed);
  CHECK(r.validDropPoses > 0);
  requireOverSite(m, r, req.site);
  const FootprintChecker checker(m, req.placed);
  CHECK_FALSE(checker.heldFree(r.waypoints.back()));  // the held block does pass over them
}

TEST_CASE("a deep 1-wide notch is unreachable for a base 1.5 wide") {
  // Floor y = 0 from x = -1 to 1, walls x = -1 and x = 1 up to y = 3; the site is the notch's
  // bottom (0, 1). Every drop pose puts the base in the notch or on the floor.
  DropRequest req;
  req.placed = {{-1, 0}, {0, 0}, {1, 0}, {-1, 1}, {1, 1}, {-1, 2}, {1, 2}, {-1, 3}, {1, 3}};
  req.site = {0, 1};
  for (GripperMode g : {GripperMode::Overhead, GripperMode::Planar}) {
    const DropResult r = DropPlanner(withMode(g)).plan(req);
    CHECK_FALSE(r.ok);
    CHECK(r.failure == DropFailure::NoClearance);
    CHECK(r.validDropPoses == 0);
  }
  const DropResult r = DropPlanner(withMode(GripperMode::Overhead)).plan(req);
  CHECK(r.reason ==
        "no clearance at site (0, 1): the robot's base collides with placed blocks at every drop "
        "pose within the capture tolerance");
}

TEST_CASE("a room behind a 1-wide door has drop poses but no approach") {
  // Walls around the 4 x 4 room x, y in [0, 3], the door at (4, 1) left open. A drop at (0, 1)
  // facing west fits inside, but a base 1.5 wide cannot pass the 1-wide door.
  DropRequest req;
  for (int i = -1; i <= 4; ++i) {
    req.placed.push_back({i, -1});
    req.placed.push_back({i, 4});
  }
  for (int j = 0; j <= 3; ++j) {
    req.placed.push_back({-1, j});
    if (j != 1) req.placed.push_back({4, j});
  }
  req.site = {0, 1};
  req.timeBudgetSeconds = 0.5;
  const DropResult r = DropPlanner(defaultRobotModel()).plan(req);
  CHECK_FALSE(r.ok);
  CHECK(r.failure == DropFailure::NoApproach);
  CHECK(r.validDropPoses > 0);
  CHECK(r.reason.rfind("no collision-free approach to site (0, 1) found within 0.5", 0) == 0);
}

TEST_CASE("a colliding start pose is reported, a filled site is a caller error") {
  DropRequest req;
  req.placed = {{0, 0}};
  req.site = {1, 0};
  req.start = Pose{0.5, 0.0, 0.0};  // the base sits on the marker
  const DropResult r = DropPlanner(defaultRobotModel()).plan(req);
  CHECK_FALSE(r.ok);
  CHECK(r.failure == DropFailure::NoStart);
  CHECK(r.reason == "the given start pose collides");
  req.site = {0, 0};
  CHECK_THROWS_WITH(DropPlanner(defaultRobotModel()).plan(req),
                    "drop site (0, 0) already holds a block");
}

TEST_CASE("every drop of a 6 x 6 square built row by row succeeds in both modes") {
  // Row by row, west to east: no site ever has blocks on two opposite sides.
  for (GripperMode g : {GripperMode::Overhead, GripperMode::Planar}) {
    const DropPlanner planner(withMode(g));
    std::vector<Cell> placed{{0, 0}};
    int ok = 0, rechecked = 0;
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 6; ++x) {
        if (x == 0 && y == 0) continue;
        DropRequest req;
        req.placed = placed;
        req.site = {x, y};
        req.seed = static_cast<unsigned>(1 + placed.size());
        req.timeBudgetSeconds = kPatientSeconds;
        const DropResult r = planner.plan(req);
        INFO("mode " << toString(g) << " site (" << x << ", " << y << "): " << r.reason);
        CHECK(r.ok);
        ok += r.ok;
        rechecked += r.denseRecheckPassed;
        placed.push_back({x, y});
      }
    CHECK(ok == 35);
    CHECK(rechecked == 35);
  }
}

TEST_CASE("a start pose facing west is inside the state space") {
  // OMPL keeps yaws in [-pi, pi): a pose given with yaw pi must be normalised, not refused.
  DropRequest req;
  req.placed = {{0, 0}};
  req.site = {1, 0};
  req.start = Pose{5.0, 0.0, kPi};
  req.timeBudgetSeconds = kPatientSeconds;
  const DropResult r = DropPlanner(defaultRobotModel()).plan(req);
  CHECK(r.failure != DropFailure::NoStart);
  CHECK(r.ok);
}

TEST_CASE("a site at the inner end of a spiral corridor is approached along the corridor") {
  // A square spiral of blocks 3 wide around a corridor 3 wide, built from its outer end: the last
  // site is its innermost cell, two turns of the corridor away from the outside. From the
  // bounding box no sampling planner finds that way within a drop's budget; the robot follows
  // the corridor, so the drop starts on it.
  std::vector<Cell> path{{0, 0}};
  const Cell dirs[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  for (int i = 0; i < 8; ++i) {
    const int length = (i / 2 + 1) * 6;
    for (int s = 0; s < length; ++s)
      path.push_back({path.back().x + dirs[i % 4].x, path.back().y + dirs[i % 4].y});
  }
  DropRequest req;
  for (const Cell p : path)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const Cell c{p.x + a, p.y + b};
        if (std::find(req.placed.begin(), req.placed.end(), c) == req.placed.end())
          req.placed.push_back(c);
      }
  req.site = {0, 0};
  req.placed.erase(std::find(req.placed.begin(), req.placed.end(), req.site));
  req.timeBudgetSeconds = 2;
  const DropResult r = DropPlanner(defaultRobotModel()).plan(req);
  INFO(r.reason);
  CHECK(r.ok);
  CHECK(r.denseRecheckPassed);
}
