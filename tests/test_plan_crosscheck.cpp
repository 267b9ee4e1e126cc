// Cross-checks that make the layers agree: the rule layer's orders, the
// geometry layer's validity and the OMPL drop layer. Fixed seeds; no assertion looks at time.
//
// Scope: designs of at most 100 cells. Beyond that the shapes are long bars, large squares and
// spirals whose drops take seconds each (bar-long-1x400: 17 s; spiral-wide, 190 cells: the drops
// into its 2-wide corridor need the robot to drive the spiral, which RRTConnect does not solve
// within its 1 s budget; see planner/README.md).

#include <catch2/catch.hpp>
#include <cmath>

#include "geometry/ShapeParser.h"
#include "geometry/Validation.h"
#include "planner/BuildPlan.h"
#include "planner/FootprintChecker.h"
#include "tests/CliRunner.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"
#include "tests/ShapeLibrary.h"

using cairn::geometry::Cell;
using cairn::geometry::ShapeMap;
using namespace cairn::planner;
using cairn::test::headerValue;
using cairn::test::slurp;
using cairn::test::sourcePath;

namespace {

constexpr std::size_t kMaxCells = 100;

// The time budget of each drop. The planner stops at its first path and its restarts are seeded,
// so a budget no loaded machine exhausts changes nothing but whether a slow machine fails a test
// that expects every drop to succeed; the failures these tests expect are immediate (no drop
// pose clears the blocks).
constexpr double kPatientSeconds = 60;

BuildPlan planRow(const ShapeMap& design, const RobotModel& robot) {
  const auto rules = cairn::verifier::ruleSetNamed("row").make(design, "");
  BuildPlanOptions options;
  options.drops.timeBudgetSeconds = kPatientSeconds;
  return planBuild(design, *rules, "row", robot, options);
}

// The robot the validation assumes: clearance c = 2 x robot-width is the side of the square that
// must fit at every point of the free space, i.e. where a c x c robot can stand (two robots of
// width robot-width side by side). So: a c x c base, the held block just ahead of it with the
// ER1's 0.05-block gap.
RobotModel validationRobot(double robotWidth) {
  RobotModel m = defaultRobotModel();
  const double c = 2 * robotWidth;
  m.baseLength = c;
  m.baseWidth = c;
  m.gripperForward = c / 2 + 0.5 + 0.05;
  return m;
}

}  // namespace

TEST_CASE("every valid design of shapes/ (up to 100 cells): row, default robot, every drop ok") {
  std::vector<std::string> files = {sourcePath("shapes/default.shape")};
  for (const char* folder : {"shapes/paper", "shapes/squares-centre"})
    for (const std::string& f : cairn::test::shapeFiles(folder)) files.push_back(f);
  for (const std::string& f : cairn::test::shapeFiles("shapes/adversarial"))
    if (headerValue(slurp(f), "expect") == "valid") files.push_back(f);
  std::size_t planned = 0, drops = 0;
  for (const std::string& f : files) {
    const ShapeMap design = cairn::geometry::readShapeFile(f);
    if (design.size() > kMaxCells) continue;
    INFO(f);
    if (!cairn::geometry::validate(design).valid) {
      // e.g. paper/fig5-gap-1-wide: a 1-wide gap
      CHECK(headerValue(slurp(f), "expect") != "valid");
      continue;
    }
    const BuildPlan plan = planRow(design, defaultRobotModel());
    CHECK(plan.schedule.complete);
    CHECK(plan.schedule.rounds.size() == design.size() - 1);  // K = 1
    for (const PlannedDrop& d : plan.drops) {
      INFO("site " << cairn::geometry::toString(d.site) << ": " << d.result.reason);
      CHECK(d.result.ok);
      CHECK(d.result.denseRecheckPassed);
    }
    drops += plan.drops.size();
    ++planned;
  }
  // The folders hold more than this; the count guards against silently skipping them all.
  CHECK(planned >= 40);
  CHECK(drops >= 1000);
}

// Whether some collision-free pose of an axis-aligned square base of side `side` (blocks of the
// whole design as obstacles) covers the centre of cell z: the base centre is searched on a
// 0.05-block grid over every position whose square contains that point.
bool baseCanCover(const ShapeMap& design, double side, Cell z) {
  RobotModel m = defaultRobotModel();
  m.baseLength = m.baseWidth = side;
  const FootprintChecker checker(m, design.cells());
  const double h = side / 2;
  const int steps = static_cast<int>(std::floor(h / 0.05 + 1e-9));
  for (int i = -steps; i <= steps; ++i)
    for (int j = -steps; j <= steps; ++j)
      if (checker.baseFree({z.x + 0.05 * i, z.y + 0.05 * j, 0.0})) return true;
  return false;
}

TEST_CASE("narrow concavities: a robot as wide as validation assumed cannot get in") {
  // Validation's clearance c = 2 x robot-width is the side of the square that must fit around
  // every point of the free space: where a c x c robot (two robots of width robot-width side by
  // side) can be. The planner's test counts contact as collision, so its robot is c - 0.1 on a
  // side (0.05 of play each way). Then the layers agree both ways on the library: on every
  // design that fails validation for narrow-concavity only, some cell of a reported region is
  // covered by no collision-free pose of that base (the approach into the concavity fails); on
  // the valid designs, every empty cell of the bounding box is covered by one.
  std::size_t invalid = 0, valid = 0;
  for (const std::string& f : cairn::test::shapeFiles("shapes/adversarial")) {
    const std::string text = slurp(f);
    const std::string expect = headerValue(text, "expect");
    if (expect != "narrow-concavity" && expect != "valid") continue;
    const ShapeMap design = cairn::geometry::parseShape(text, f);
    // width-huge-*: a robot-width of thousands of blocks, beyond what sampling poses can cover.
    if (design.size() > kMaxCells || design.robotWidth() > 5) continue;
    INFO(f);
    const auto report = cairn::geometry::validate(design);
    const double side = 2 * design.robotWidth() - 0.1;
    if (expect == "valid") {
      REQUIRE(report.valid);
      const auto& b = design.bounds();
      for (int y = b.minY; y <= b.maxY; ++y)
        for (int x = b.minX; x <= b.maxX; ++x)
          if (!design.contains({x, y})) {
            INFO("cell " << cairn::geometry::toString({x, y}));
            CHECK(baseCanCover(design, side, {x, y}));
          }
      ++valid;
      continue;
    }
    REQUIRE(report.problems.size() >= 1);
    bool someUncovered = false;
    for (const auto& p : report.problems) {
      REQUIRE(p.kind == "narrow-concavity");
      for (Cell z : p.cells) someUncovered = someUncovered || !baseCanCover(design, side, z);
    }
    CHECK(someUncovered);
    ++invalid;
  }
  CHECK(invalid >= 20);
  CHECK(valid >= 20);
}

TEST_CASE("notch-1-wide: the notch floor as last block fails for the 2 x 2 robot, no clearance") {
  // M#.## / ##### / #####: the notch is (2, 0); its floor site is (2, -1).
  const ShapeMap design = cairn::geometry::readShapeFile(sourcePath("shapes/adversarial/notch-1-wide.shape"));
  DropRequest r;
  for (Cell c : design.cells())
    if (c != Cell{2, -1}) r.placed.push_back(c);
  r.site = {2, -1};
  const DropResult wide = DropPlanner(validationRobot(1.0)).plan(r);
  CHECK(wide.failure == DropFailure::NoClearance);
  CHECK(wide.reason ==
        "no clearance at site (2, -1): the robot's base collides with placed blocks at every "
        "drop pose within the capture tolerance");
  // The ER1 default (1.5 wide) does not fit either: the notch is 1 wide.
  CHECK(DropPlanner(defaultRobotModel()).plan(r).failure == DropFailure::NoClearance);
  // The planner still builds the design: it fills the floor before the notch has walls.
  const BuildPlan plan = planRow(design, validationRobot(1.0));
  CHECK(plan.ok());
}

TEST_CASE("blocks on opposite sides: planar has no clearance, overhead drops over them") {
  // ### / M##: the order (0, 1), (1, 1), (2, 1), (2, 0), (1, 0) leaves (1, 0) last, between the
  // marker and (2, 0). `physical` (Fig. 2A) refuses it; adjacent allows it.
  const ShapeMap design = cairn::geometry::parseShape("###\nM##\n", "opposite.shape");
  const std::vector<Cell> order = {{0, 1}, {1, 1}, {2, 1}, {2, 0}, {1, 0}};
  const auto physical = cairn::verifier::ruleSetNamed("physical").make(design, "");
  const auto replayed = cairn::verifier::replay(design, *physical, order);
  REQUIRE(replayed.refused.has_value());
  CHECK(*replayed.refused == 4);
  CHECK(replayed.steps.back().reason.find("blocked") != std::string::npos);

  std::vector<std::vector<Cell>> rounds;
  for (Cell c : order) rounds.push_back({c});
  RobotModel planar = defaultRobotModel();
  planar.gripper = GripperMode::Planar;
  DropOptions patient;
  patient.timeBudgetSeconds = kPatientSeconds;
  const std::vector<PlannedDrop> p = planDrops(design, rounds, planar, patient);
  REQUIRE(p.size() == 5);
  for (std::size_t i = 0; i < 4; ++i) CHECK(p[i].result.ok);
  CHECK(p[4].result.failure == DropFailure::NoClearance);
  CHECK(p[4].result.reason ==
        "no clearance at site (1, 0): in planar mode the held block overlaps placed blocks at "
        "every drop pose within the capture tolerance");

  // Overhead: the held block rides over (0, 0) and (2, 0) (2 in above 1.5-in blocks); the base
  // stays south of row 0, outside the structure. The drop succeeds, so Fig. 2A's rule is
  // conservative for the ER1's overhead gripper and exact for a planar one.
  const std::vector<PlannedDrop> o = planDrops(design, rounds, defaultRobotModel(), patient);
  REQUIRE(o.size() == 5);
  CHECK(o[4].result.ok);
  CHECK(o[4].result.denseRecheckPassed);
  const FootprintChecker checker(defaultRobotModel(), o[4].structure);
  const Pose drop = o[4].result.waypoints.back();
  CHECK(drop.y < -1.0);  // the base centre is south of the row
  CHECK_FALSE(checker.heldFree(drop));  // the held block overlaps the blocks beside the site
  CHECK(checker.baseFree(drop));
}

TEST_CASE("two robots never fail where one succeeds: the corner-marker 8 x 8 square") {
  // The rule-level schedule pairs sites that block each other's approach for the 1.5-wide base;
  // the plan must then group the one-robot drop-feasible order into rounds instead of failing.
  const ShapeMap design = cairn::geometry::readShapeFile(sourcePath("shapes/paper/square-08.shape"));
  const auto rules = cairn::verifier::ruleSetNamed("row").make(design, "");
  BuildPlanOptions options;
  options.schedule.robots = 2;
  options.drops.timeBudgetSeconds = kPatientSeconds;
  const BuildPlan plan = planBuild(design, *rules, "row", defaultRobotModel(), options);
  REQUIRE(plan.schedule.complete);
  CHECK(plan.schedule.dropAware);
  CHECK(checkSchedule(design, *rules, 2, plan.schedule.rounds) == "");
  // Fewer rounds than one robot's 63, at least the lower bound ceil(63 / 2).
  CHECK(plan.schedule.rounds.size() < design.size() - 1);
  CHECK(plan.schedule.rounds.size() >= 32);
  for (const PlannedDrop& d : plan.drops) {
    INFO("site " << cairn::geometry::toString(d.site) << ": " << d.result.reason);
    CHECK(d.result.ok);
  }
  CHECK(plan.drops.size() == design.size() - 1);
}
