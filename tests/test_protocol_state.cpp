// A robot algorithm whose robots keep a state field of their own ("patient",
// tests/PatientProtocol.h), added by one file and the one registry line below: the swarm core,
// the simulator and the robot-level search run it unchanged, its field stored by the protocol's
// own coding (planner/protocols/ProtocolStateCoding.h). The counts are derived by hand.

#include <catch2/catch.hpp>
#include <memory>
#include <string>

#include "geometry/ShapeParser.h"
#include "planner/MemoryAbstraction.h"
#include "planner/RobotAlgorithms.h"
#include "planner/RobotVerifier.h"
#include "planner/Simulator.h"
#include "planner/Swarm.h"
#include "planner/protocols/RobotProtocol.h"
#include "tests/PatientProtocol.h"

using namespace cairn;

namespace {

const bool registered = (planner::registerRobotAlgorithm(test::patientAlgorithm()), true);

const planner::RobotAlgorithmInfo& patient() {
  REQUIRE(registered);
  const planner::RobotAlgorithmInfo* info = planner::findRobotAlgorithm("patient");
  REQUIRE(info != nullptr);
  return *info;
}

geometry::ShapeMap shape(const std::string& text) { return geometry::parseShape(text, "test"); }

}  // namespace

TEST_CASE("patient: the optional protocol parts it does not give are absent") {
  const planner::Swarm swarm(shape("M#\n"), patient(), 1);
  const planner::RobotProtocol& protocol = swarm.protocol();
  CHECK(protocol.stateCoding() != nullptr);
  CHECK(protocol.drawing() == nullptr);
  CHECK(protocol.symmetry() == nullptr);
  CHECK(protocol.memory() == nullptr);
  CHECK(swarm.view(swarm.initial()).faces.empty());
  CHECK(planner::robotSymmetryObstacle(swarm) ==
        "the protocol does not say that robot ids play no part in it");
  CHECK(planner::memoryAbstractionObstacle(swarm) ==
        "algorithm patient's protocol gives no abstraction of its robots' memory");
}

TEST_CASE("patient: robot-level verification counts the states its own field tells apart") {
  // The design is the marker and the site east of it; one robot. The marker alone has four
  // perimeter poses, one per face (SPEC §5): P0 south facing east, P1 east facing north (on the
  // design site), P2 north facing west, P3 west facing south; each step rounds a corner to the
  // next. The robot arrives at any Pi with count 0, and from (Pi, m) walks to (Pi+1, min(m + 1,
  // 2)) unless it stands on P1 with m = 2, where it attaches. Every (Pi, m), m = 0, 1, 2, is
  // reached (m = 0 on arrival, then each walk adds one), so: the initial state, 4 x 3 Seeking
  // states and the complete one, 14 states; 4 arrivals and one step from each Seeking state, 16
  // transitions; no robot is ever stuck, so the design is built.
  const planner::Swarm swarm(shape("M#\n"), patient(), 1);
  planner::InterleavingOptions options;
  for (const bool reduce : {true, false}) {
    INFO("reduce " << reduce);
    const planner::RobotVerification v = planner::verifyRobots(swarm, options, reduce);
    CHECK(v.verdict == verifier::Verdict::Correct);
    CHECK(v.states == 14);
    CHECK(v.transitions == 16);
    CHECK(v.completeStates == 1);
    CHECK(v.deadlocks == 0);
    CHECK(v.rules == "robots:patient");
    CHECK(v.algorithm == "patient");
  }
}

TEST_CASE("patient: the simulator runs it, a robot attaching after two to five moves") {
  // From P3 the robot needs 2 moves to stand on P1 with m = 2, from P2 3, from P1 4 (it passes
  // P1 with m = 0), from P0 5 (it passes P1 with m = 1).
  planner::SimulationOptions o;
  o.algorithmInfo = &patient();
  o.robots = 1;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    o.seed = seed;
    const planner::RunResult r = planner::simulateRun(shape("M#\n"), o);
    INFO("seed " << seed << ": " << r.endReason);
    CHECK(r.complete);
    CHECK(r.blocksAttached == 1);
    CHECK(r.steps >= 2);
    CHECK(r.steps <= 5);
  }
  // A bar is built whatever the order: each empty site touches the structure at one end only.
  o.robots = 3;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    o.seed = seed;
    const planner::RunResult r = planner::simulateRun(shape("M###\n"), o);
    INFO("seed " << seed << ": " << r.endReason);
    CHECK(r.complete);
    CHECK(r.blocksAttached == 3);
  }
}

TEST_CASE("a protocol that keeps state without a coding for it is refused") {
  // Its robots' memory would be lost by the robot-level search, which stores only what a coding
  // writes.
  class Uncoded final : public planner::RobotProtocol {
   public:
    std::string ruleSetName() const override { return "uncoded"; }
    std::string rulesName() const override { return "uncoded"; }
    void initialize(planner::Swarm::State& s) const override {
      s.robotMemory.assign(s.robots.size(), 0);
    }
    bool seek(planner::RobotStep&) const override { return false; }
    bool wantsSite(const planner::Swarm::State&, std::size_t, geometry::Cell,
                   geometry::Cell) const override {
      return false;
    }
    std::size_t permittedSites(const planner::Swarm::State&) const override { return 0; }
    bool anySitePermitted(const planner::Swarm::State&) const override { return false; }
  };
  planner::RobotAlgorithmInfo info;
  info.name = "uncoded";
  info.markerRules = geometry::Algorithm::A1C;
  info.make = [](const planner::Swarm&) -> std::unique_ptr<planner::RobotProtocol> {
    return std::make_unique<Uncoded>();
  };
  CHECK_THROWS_WITH(planner::Swarm(shape("M#\n"), info, 1),
                    "swarm: algorithm uncoded keeps protocol state but gives no coding for it");
}
