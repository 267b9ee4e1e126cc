// The robot step machines (planner/Swarm.h) and the simulator (planner/Simulator.h): every
// algorithm builds the library's valid designs, runs repeat under their seed, a hand-checked 1A
// trace, 1B's lost robot, Alg 2's row-lock contention, the faults, and a moved swarm.

#include <catch2/catch.hpp>
#include <array>
#include <filesystem>
#include <memory>

#include "geometry/ShapeParser.h"
#include "geometry/Validation.h"
#include "planner/Simulator.h"
#include "planner/Swarm.h"
#include "verifier/rules/Alg2.h"
#include "tests/ShapeLibrary.h"

namespace fs = std::filesystem;
using namespace cairn;
using geometry::Algorithm;
using geometry::Cell;
using geometry::Direction;
using planner::RobotPhase;
using planner::Swarm;

namespace {

std::string source(const std::string& rel) { return std::string(CAIRN_SOURCE_DIR) + "/" + rel; }

geometry::ShapeMap load(const std::string& rel) { return geometry::readShapeFile(source(rel)); }

planner::RunResult run(const geometry::ShapeMap& design, Algorithm a, int robots,
                       std::uint64_t seed, planner::FaultOptions faults = {}) {
  planner::SimulationOptions o;
  o.algorithm = a;
  o.robots = robots;
  o.seed = seed;
  o.faults = faults;
  return planner::simulateRun(design, o);
}

bool validFor(const geometry::ShapeMap& design, Algorithm a) {
  geometry::ValidationOptions vo;
  vo.algorithm = a;
  return geometry::validate(design, vo).valid;
}

constexpr Algorithm kAll[] = {Algorithm::A1A, Algorithm::A1B, Algorithm::A1C, Algorithm::A2};

// Applies robot r's only possible step (arrivals: the one with index `arrival`) and returns its
// label. Fails the test when r cannot act.
std::string act(const Swarm& swarm, Swarm::State& s, std::size_t r, std::size_t arrival = 0) {
  std::string label;
  Swarm::Choice c;
  c.arrival = arrival;
  REQUIRE(swarm.step(s, r, c, nullptr, &label));
  return label;
}

}  // namespace

TEST_CASE("every algorithm builds the demo T and paper squares for 1, 3 and 10 robots", "[swarm]") {
  const std::vector<std::string> corner = {"shapes/default.shape", "shapes/paper/square-04.shape",
                                           "shapes/paper/square-07.shape",
                                           "shapes/paper/fig3-corner-12x8.shape"};
  const std::vector<std::string> centre = {"shapes/squares-centre/square-05.shape",
                                           "shapes/squares-centre/square-08.shape",
                                           "shapes/paper/fig6-centre-13x9.shape"};
  for (Algorithm a : kAll)
    for (const auto& files : {corner, centre})
      for (const std::string& f : files) {
        const auto design = load(f);
        if (!validFor(design, a)) continue;  // 1A needs the marker's distinct edge outside
        for (int robots : {1, 3, 10})
          for (std::uint64_t seed : {1, 2, 3}) {
            INFO(f << " Alg " << geometry::toString(a) << " robots " << robots << " seed " << seed);
            const auto r = run(design, a, robots, seed);
            CHECK(r.complete);
            CHECK(r.endReason == "complete");
            CHECK(r.blocksAttached == design.size() - 1);
            CHECK(r.missing == 0);
            CHECK(r.misplaced == 0);
            CHECK((r.messages > 0) == (a == Algorithm::A2));
          }
      }
}

TEST_CASE("every algorithm builds a sample of the valid adversarial designs", "[swarm]") {
  int designs = 0, runs = 0;
  // The sample: at most 100 cells (the 1 x 400 bar is for the benchmarks).
  for (const auto& [path, design] : test::validLibraryShapes("shapes/adversarial", 100)) {
    ++designs;
    for (Algorithm a : kAll) {
      if (!validFor(design, a)) continue;
      for (int robots : {1, 3, 10})
        for (std::uint64_t seed : {1, 2}) {
          INFO(fs::path(path).filename().string()
               << " Alg " << geometry::toString(a) << " robots " << robots << " seed " << seed);
          const auto r = run(design, a, robots, seed);
          CHECK(r.complete);
          ++runs;
        }
    }
  }
  CHECK(designs >= 40);
  CHECK(runs >= 600);
}

TEST_CASE("a run repeats under its seed and differs under another", "[swarm]") {
  const auto design = load("shapes/squares-centre/square-10.shape");
  for (Algorithm a : {Algorithm::A1B, Algorithm::A1C, Algorithm::A2}) {
    const auto x = run(design, a, 10, 7), y = run(design, a, 10, 7), z = run(design, a, 10, 8);
    CHECK(x.steps == y.steps);
    CHECK(x.ticks == y.ticks);
    CHECK(x.maxSites == y.maxSites);
    CHECK(x.messages == y.messages);
    CHECK(x.lostRobots == y.lostRobots);
    CHECK((x.steps != z.steps || x.ticks != z.ticks));
  }
}

TEST_CASE("one robot running 1A on a domino: the exact trace", "[swarm]") {
  // M# with the marker's distinct edge south: position is established at (0, -1) facing east.
  geometry::ShapeHeader h;
  h.markerEdge = Direction::South;
  const geometry::ShapeMap design({{0, 0}, {1, 0}}, h);
  const Swarm swarm(design, Algorithm::A1A, 1);
  Swarm::State s = swarm.initial();
  // The marker's outer contour, from below the marker: (0,-1) E, (1,0) N, (0,1) W, (-1,0) S.
  const auto poses = swarm.arrivalPoses(s);
  REQUIRE(poses.size() == 4);
  CHECK(geometry::toString(poses[1]) == "(1, 0) facing north");
  std::vector<std::string> trace;
  planner::SwarmCounters counters;
  Swarm::Choice c;
  c.arrival = 1;
  std::string label;
  REQUIRE(swarm.step(s, 0, c, &counters, &label));
  trace.push_back(label);
  while (!swarm.complete(s)) {
    REQUIRE(swarm.step(s, 0, {}, &counters, &label));
    trace.push_back(label);
  }
  CHECK(trace == std::vector<std::string>{
                     "robot 0 arrives at (1, 0) facing north",
                     "robot 0 locating, moves to (0, 1) facing west",
                     "robot 0 locating, moves to (-1, 0) facing south",
                     "robot 0 locating, moves to (0, -1) facing east",
                     // at the marker's south face: it knows where it is; (0,-1) is not a design
                     // site and the next move rounds a corner, so seen-row-start is set
                     "robot 0 moves to (1, 0) facing north",
                     // a design site at an end of row with seen-row-start: attach
                     "robot 0 attaches at (1, 0)"});
  CHECK(counters.steps == 4);
  CHECK(counters.blocksAttached == 1);
  CHECK(s.robots[0].phase == RobotPhase::Away);
  // Nothing is left to do.
  std::vector<Swarm::Successor> next;
  swarm.successors(s, 0, next);
  CHECK(next.empty());
}

TEST_CASE("successors: one per arrival pose, one for a step, none when waiting", "[swarm]") {
  const auto design = load("shapes/default.shape");
  planner::SwarmOptions o;
  o.collisions.shareSites = false;
  const Swarm swarm(design, Algorithm::A1C, 2, o);
  Swarm::State s = swarm.initial();
  std::vector<Swarm::Successor> next;
  swarm.successors(s, 0, next);
  // The marker alone has 4 contour poses; under wait semantics at most 4 - 1 robots fit.
  REQUIRE(next.size() == 4);
  CHECK(next[0].label == "robot 0 arrives at (0, -1) facing east");
  std::vector<std::uint8_t> a, b;
  swarm.encode(next[0].state, a);
  swarm.encode(next[1].state, b);
  CHECK(a != b);
  s = next[0].state;
  // Robot 1 may arrive anywhere but on robot 0's site.
  next.clear();
  swarm.successors(s, 1, next);
  CHECK(next.size() == 3);
  // Robot 1 arrives at (1, 0) facing north, right where robot 0 (round the corner) goes next.
  act(swarm, s, 1, 0);
  CHECK(s.robots[1].x == 1);
  CHECK(s.robots[1].y == 0);
  next.clear();
  swarm.successors(s, 0, next);
  // Robot 0 at (0, -1) facing east (not a design site) rounds the corner onto (1, 0): robot 1
  // is there, so under wait semantics it cannot act.
  CHECK(next.empty());
}

TEST_CASE("1B: a robot returning to a structure it knows nothing of is lost", "[swarm]") {
  // The 3 x 3 square, marker in the centre. Robot 0 builds until the marker is enclosed; robot
  // 1 has never been at the structure, so its label map holds only the marker.
  const auto design = load("shapes/squares-centre/square-03.shape");
  const Swarm swarm(design, Algorithm::A1B, 2);
  Swarm::State s = swarm.initial();
  const auto enclosed = [&] {
    for (Direction d : geometry::kDirections)
      if (!swarm.occupied(s, geometry::neighbour({0, 0}, d))) return false;
    return true;
  };
  int guard = 0;
  while (!enclosed() && ++guard < 1000) act(swarm, s, 0);
  REQUIRE(enclosed());
  REQUIRE(!swarm.complete(s));
  act(swarm, s, 1);  // arrives
  const std::size_t tour = swarm.arrivalPoses(s).size();
  planner::SwarmCounters counters;
  std::string label;
  std::size_t moves = 0;
  while (s.robots[1].phase == RobotPhase::Locating) {
    REQUIRE(swarm.step(s, 1, {}, &counters, &label));
    if (s.robots[1].phase == RobotPhase::Locating) ++moves;
  }
  CHECK(s.robots[1].phase == RobotPhase::Lost);
  CHECK(label == "robot 1 is lost: a full tour from its arrival passed no block it knows");
  CHECK(moves == tour);  // one full tour of the contour, then it gives up
  CHECK(counters.lostRobots == 1);
  std::vector<Swarm::Successor> next;
  swarm.successors(s, 1, next);
  CHECK(next.empty());  // a lost robot stops contributing
  // Robot 0 still knows every block (it placed them) and finishes the square.
  guard = 0;
  while (!swarm.complete(s) && ++guard < 1000) act(swarm, s, 0);
  CHECK(swarm.complete(s));
}

TEST_CASE("1B loses robots on a centre square with ten robots and still completes", "[swarm]") {
  const auto design = load("shapes/squares-centre/square-10.shape");
  std::uint64_t lost = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto r = run(design, Algorithm::A1B, 10, seed);
    CHECK(r.complete);
    lost += r.lostRobots;
  }
  CHECK(lost > 0);
  // 1C reads coordinates from any block: never lost.
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    CHECK(run(design, Algorithm::A1C, 10, seed).lostRobots == 0);
}

TEST_CASE("Alg 2: two robots request the row lock in one row at once; the lower id wins",
          "[swarm]") {
  // A 3 x 2 rectangle, marker south-west; the south row is built, the north row is open.
  const geometry::ShapeMap design({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}});
  const Swarm swarm(design, Algorithm::A2, 2);
  const auto rules = verifier::makeAlg2(design, verifier::Alg2Variant::Fixed);
  Swarm::State s = swarm.initial();
  for (Cell c : {Cell{1, 0}, Cell{2, 0}}) {
    std::vector<std::uint8_t> next(s.blockState.size());
    rules->attach(verifier::CellSetView{s.structure}, s.blockState,
                  static_cast<std::size_t>(design.indexOf(c)), next);
    s.blockState = next;
    const auto i = static_cast<std::size_t>(design.indexOf(c));
    s.structure[0] |= verifier::Word{1} << i;
  }
  // Robot 0 north of (0, 0), robot 1 north of (2, 0), both facing west (block on the left).
  for (std::size_t r : {0u, 1u}) {
    s.robots[r].phase = RobotPhase::Seeking;
    s.robots[r].x = static_cast<std::int16_t>(r == 0 ? 0 : 2);
    s.robots[r].y = 1;
    s.robots[r].heading = Direction::West;
  }
  // The run a lock from (0, 0)'s north face travels: (0, 0), then east (its right side).
  CHECK(verifier::rowLockPath(design, verifier::CellSetView{s.structure}, 0, Direction::North) ==
        std::vector<std::size_t>{0, 1, 2});
  CHECK(verifier::rowLockPath(design, verifier::CellSetView{s.structure}, 2, Direction::North) ==
        std::vector<std::size_t>{2, 1, 0});

  SECTION("the higher id asks to proceed first and is refused") {
    planner::SwarmCounters n;
    std::string label;
    REQUIRE(swarm.step(s, 0, {}, &n, &label));
    CHECK(label == "robot 0 requests the row lock at (0, 1)");
    CHECK(n.messages == 4);  // (0,0) -> (1,0) -> (2,0) and the confirmations back
    REQUIRE(swarm.step(s, 1, {}, &n, &label));
    CHECK(label == "robot 1 requests the row lock at (2, 1)");
    CHECK(n.messages == 8);
    REQUIRE(swarm.step(s, 1, {}, &n, &label));
    CHECK(label ==
          "robot 1 is refused the row lock at (2, 1) (robot 0 asked for the same row and has "
          "the lower id), moves to (1, 1) facing west");
    CHECK(n.lockConflicts == 1);
    CHECK(n.steps == 1);
    REQUIRE(swarm.step(s, 0, {}, &n, &label));
    CHECK(label == "robot 0 attaches at (0, 1)");
    // the lock closes (1,0) and (2,0)'s north faces (2 hops); the new block hears from (0,0)
    // (1) and (0,0) tells (1,0) its north face is a corner now (1)
    CHECK(n.messages == 12);
    CHECK(swarm.occupied(s, {0, 1}));
    CHECK(!swarm.occupied(s, {2, 1}));
  }
  SECTION("the lower id proceeds first; the other finds the row closed") {
    planner::SwarmCounters n;
    std::string label;
    swarm.step(s, 0, {}, &n, &label);
    swarm.step(s, 1, {}, &n, &label);
    REQUIRE(swarm.step(s, 0, {}, &n, &label));
    CHECK(label == "robot 0 attaches at (0, 1)");
    REQUIRE(swarm.step(s, 1, {}, &n, &label));
    CHECK(label ==
          "robot 1 is refused at (2, 1) (the row is closed now), moves to (1, 1) facing west");
    CHECK(n.lockConflicts == 0);
  }
  SECTION("a request alone is granted") {
    std::string label;
    act(swarm, s, 1);
    CHECK(act(swarm, s, 1) == "robot 1 attaches at (2, 1)");
  }
}

TEST_CASE("Alg 2 counts messages, and the literal protocol dead-ends where alg2-fixed does not",
          "[swarm]") {
  const auto design = load("shapes/default.shape");
  const auto fixed = run(design, Algorithm::A2, 3, 1);
  CHECK(fixed.complete);
  CHECK(fixed.messages > 0);
  planner::SimulationOptions o;
  o.algorithm = Algorithm::A2;
  o.robots = 3;
  o.alg2Literal = true;
  const auto literal = planner::simulateRun(design, o);
  CHECK(!literal.complete);
  CHECK(literal.endReason == "dead end: no site is attachable (alg2)");
  CHECK(literal.missing > 0);
}

TEST_CASE("miscounts misplace blocks with 1A, are corrected by 1B/1C, and do not touch 2",
          "[swarm]") {
  planner::FaultOptions f;
  f.miscountRate = 0.01;
  const auto corner = load("shapes/paper/square-10.shape");
  const auto centre = load("shapes/squares-centre/square-10.shape");
  std::uint64_t misplaced1A = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto r = run(corner, Algorithm::A1A, 10, seed, f);
    misplaced1A += r.misplaced;
    CHECK(r.complete == (r.misplaced == 0 && r.missing == 0));
    CHECK(r.corrections == 0);  // 1A never re-reads its position
  }
  CHECK(misplaced1A > 0);
  for (Algorithm a : {Algorithm::A1C, Algorithm::A2})
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const auto r = run(centre, a, 10, seed, f);
      CHECK(r.complete);
      CHECK(r.misplaced == 0);
      CHECK((r.corrections > 0) == (a == Algorithm::A1C));
    }
  std::uint64_t corrections1B = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    corrections1B += run(centre, Algorithm::A1B, 10, seed, f).corrections;
  CHECK(corrections1B > 0);
}

TEST_CASE("failed attachments are counted and the build still completes", "[swarm]") {
  planner::FaultOptions f;
  f.dropRate = 0.1;
  const auto design = load("shapes/paper/square-07.shape");
  for (Algorithm a : kAll) {
    const auto r = run(design, a, 5, 3, f);
    INFO("Alg " << geometry::toString(a));
    CHECK(r.complete);
    CHECK(r.failedAttachments > 0);
    CHECK(r.blocksAttached == design.size() - 1);
  }
}

TEST_CASE("robot loss: the survivors finish the build", "[swarm]") {
  const auto design = load("shapes/paper/square-07.shape");
  planner::FaultOptions f;
  f.robotLoss = 9;
  for (Algorithm a : {Algorithm::A1A, Algorithm::A1C, Algorithm::A2}) {
    const auto r = run(design, a, 10, 5, f);
    INFO("Alg " << geometry::toString(a));
    CHECK(r.removedRobots == 9);
    CHECK(r.complete);
  }
  f.robotLoss = 10;
  f.robotLossTick = 3;
  const auto none = run(design, Algorithm::A2, 10, 5, f);
  CHECK(!none.complete);
  CHECK(none.endReason == "no robot left (lost or removed)");
}

TEST_CASE("collision semantics: waiting and dropping on robots both finish", "[swarm]") {
  const auto design = load("shapes/paper/square-07.shape");
  for (Algorithm a : kAll)
    for (bool share : {false, true})
      for (bool drop : {false, true}) {
        planner::SimulationOptions o;
        o.algorithm = a;
        o.robots = 10;
        o.seed = 11;
        o.collisions.shareSites = share;
        o.collisions.dropOnRobot = drop;
        const auto r = planner::simulateRun(design, o);
        INFO("Alg " << geometry::toString(a) << " " << planner::toString(o.collisions));
        CHECK(r.complete);
        // Robots back off from a block dropped on them, or, sharing a site they all want,
        // when the lowest id takes it; under wait semantics robots never share a site.
        CHECK((r.displacedRobots > 0) == share);
      }
  CHECK(planner::toString(planner::CollisionSemantics{}) == "share-sites, no-drop-on-robot");
  CHECK(planner::toString(planner::CollisionSemantics{false, true, true}) ==
        "wait, drop-on-robot, first-wins");
}

TEST_CASE("snapshots: the view shows blocks, robots and Alg 2's faces", "[swarm]") {
  const auto design = load("shapes/paper/square-04.shape");
  planner::SimulationOptions o;
  o.algorithm = Algorithm::A2;
  o.robots = 3;
  o.snapshotEvery = 5;
  std::vector<planner::SwarmView> views;
  o.snapshot = [&](const planner::SwarmView& v) { views.push_back(v); };
  const auto r = planner::simulateRun(design, o);
  REQUIRE(views.size() == r.ticks / 5 + 1 + (r.ticks % 5 ? 1 : 0));
  CHECK(views.front().tick == 0);
  CHECK(views.front().blocks == std::vector<Cell>{{0, 0}});
  CHECK(views.front().robots.empty());  // everyone still at the cache
  CHECK(views.back().tick == r.ticks);
  CHECK(views.back().blocks.size() == 16);
  CHECK(views.back().faces.size() == 16);
  CHECK(views.back().caption == "2, tick " + std::to_string(r.ticks) + ", 16 of 16 blocks");
}

TEST_CASE("a run without faults that misses the design is an error naming the seed", "[swarm]") {
  // simulateRun's precondition is a valid design; this one breaks it on purpose: a design cell
  // on an island inside a hole can never be reached, so the run dead-ends one block short.
  const auto design = load("shapes/adversarial/island-in-hole.shape");
  REQUIRE(!validFor(design, Algorithm::A1C));
  CHECK_THROWS_WITH(run(design, Algorithm::A1C, 3, 3),
                    "seed 3: algorithm 1C ended without faults with 1 design sites empty and 0 "
                    "blocks misplaced: dead end: no site is attachable (alg1)");
}

namespace {

// What a fixed drive of a swarm shows: robots in turn from the initial state, each arriving at
// the first eligible pose, until the design is complete or 4000 steps have passed. At each step
// the label and the permitted sites (both answered by the protocol), at the end the picture.
struct Drive {
  std::vector<std::string> labels;
  std::vector<std::size_t> permitted;
  std::vector<std::string> firstSuccessors;  // robot 0's successors in the initial state
  bool complete = false;
  std::vector<Cell> blocks;
  std::vector<std::array<std::uint8_t, 4>> faces;
  std::vector<Cell> robotSites;
};

Drive drive(const Swarm& swarm) {
  Drive d;
  Swarm::State s = swarm.initial();
  std::vector<Swarm::Successor> next;
  swarm.successors(s, 0, next);
  for (const auto& n : next) d.firstSuccessors.push_back(n.label);
  for (std::size_t k = 0; k < 4000 && !swarm.complete(s); ++k) {
    std::string label;
    if (!swarm.step(s, k % swarm.robots(), Swarm::Choice{}, nullptr, &label)) continue;
    d.labels.push_back(label);
    d.permitted.push_back(swarm.permittedSites(s));
  }
  d.complete = swarm.complete(s);
  const planner::SwarmView v = swarm.view(s);
  CHECK(v.design == &swarm.design());
  d.blocks = v.blocks;
  d.faces = v.faces;
  for (const planner::RobotMark& m : v.robots) d.robotSites.push_back(m.site);
  return d;
}

void requireSameDrive(const Drive& a, const Drive& b) {
  CHECK(a.labels == b.labels);
  CHECK(a.permitted == b.permitted);
  CHECK(a.firstSuccessors == b.firstSuccessors);
  CHECK(a.complete == b.complete);
  CHECK(a.blocks == b.blocks);
  CHECK(a.faces == b.faces);
  CHECK(a.robotSites == b.robotSites);
}

}  // namespace

TEST_CASE("a moved swarm steps and draws as the swarm it was moved from", "[swarm]") {
  // The protocol refers to its swarm; a moved swarm whose protocol still referred to the old
  // object would read an emptied design while the old object lives, and freed memory after.
  const auto design = load("shapes/paper/square-04.shape");
  struct Case {
    Algorithm algorithm;
    bool literal;
  };
  for (const Case c :
       {Case{Algorithm::A1A, false}, Case{Algorithm::A1B, false}, Case{Algorithm::A1C, false},
        Case{Algorithm::A2, false}, Case{Algorithm::A2, true}}) {
    const std::string name(geometry::toString(c.algorithm));
    CAPTURE(name, c.literal);
    planner::SwarmOptions so;
    so.alg2Literal = c.literal;
    const Drive fresh = drive(Swarm(design, c.algorithm, 3, so));
    REQUIRE(fresh.labels.size() > 16);
    CHECK(fresh.complete);

    auto original = std::make_unique<Swarm>(design, c.algorithm, 3, so);
    Swarm moved(std::move(*original));
    requireSameDrive(drive(moved), fresh);
    original.reset();  // nothing of the moved swarm may refer to the old object
    requireSameDrive(drive(moved), fresh);
    const Swarm again(std::move(moved));
    CHECK(again.protocolName() == (c.algorithm == Algorithm::A2
                                       ? std::string(c.literal ? "alg2" : "alg2-fixed")
                                       : std::string()));
    requireSameDrive(drive(again), fresh);
  }
}
