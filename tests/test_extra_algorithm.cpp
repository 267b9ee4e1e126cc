// A fifth robot algorithm defined here, outside planner/, to show that an algorithm is one protocol
// and one registry entry: "1C-eager" is Alg 1C without the row-start condition (line 9 of Alg 1
// attaches at the end of a row whether or not the robot has passed the start of one). The swarm
// core, the simulator and the robot-level verifier run it unchanged.

#include <catch2/catch.hpp>
#include <memory>
#include <string>

#include "geometry/ShapeParser.h"
#include "planner/RobotAlgorithms.h"
#include "planner/RobotVerifier.h"
#include "planner/Simulator.h"
#include "planner/Swarm.h"
#include "planner/protocols/Alg1Protocol.h"
#include "tests/Alg1Eager.h"

using namespace cairn;

namespace {

using test::eagerAlgorithm;

const bool registered = (planner::registerRobotAlgorithm(eagerAlgorithm()), true);

const planner::RobotAlgorithmInfo& eager() {
  REQUIRE(registered);
  const planner::RobotAlgorithmInfo* info = planner::findRobotAlgorithm("1C-eager");
  REQUIRE(info != nullptr);
  return *info;
}

geometry::ShapeMap shape(const std::string& text) { return geometry::parseShape(text, "test"); }

}  // namespace

TEST_CASE("extra algorithm: registered after the paper's four, named in the lists") {
  const auto& all = planner::robotAlgorithms();
  REQUIRE(all.size() >= 5);
  CHECK(all[0].name == "1A");
  CHECK(all[3].name == "2");
  CHECK(&eager() != &all[3]);
  CHECK(planner::robotAlgorithmNames() == "1A, 1B, 1C, 2 or 1C-eager");
  CHECK(planner::robotAlgorithmNames(true) == "1A, 1B, 1C or 2");
  CHECK_THROWS_AS(planner::registerRobotAlgorithm(eagerAlgorithm()), std::invalid_argument);
}

TEST_CASE("extra algorithm: the simulator builds a bar, where no rule can leave a gap") {
  // Every empty design site of a one-cell-wide bar touches the structure at one end only, so any
  // rule that attaches only next to blocks builds it contiguously.
  const auto bar = shape("marker-edge = west\nM#####\n");
  planner::SimulationOptions o;
  o.algorithmInfo = &eager();
  o.robots = 3;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    o.seed = seed;
    const planner::RunResult r = planner::simulateRun(bar, o);
    INFO("seed " << seed << ": " << r.endReason);
    CHECK(r.complete);
    CHECK(r.blocksAttached == 5);
    CHECK(r.misplaced == 0);
  }
}

TEST_CASE("extra algorithm: robot-level verification runs it, with and without the reduction") {
  const auto bar = shape("marker-edge = west\nM###\n");
  const planner::Swarm swarm(bar, eager(), 2);
  CHECK(swarm.algorithmInfo().name == "1C-eager");
  CHECK(planner::robotRulesName(swarm) == "robots:1C-eager");
  planner::InterleavingOptions options;
  const auto reduced = planner::verifyRobots(swarm, options, true);
  const auto full = planner::verifyRobots(swarm, options, false);
  CHECK(reduced.verdict == verifier::Verdict::Correct);
  CHECK(full.verdict == verifier::Verdict::Correct);
  CHECK(reduced.algorithm == "1C-eager");
  CHECK(reduced.states <= full.states);

  // Without the row-start condition a robot at the far end of an empty row attaches there, so
  // the row can be started from both ends and its middle site ends between two blocks: blocked.
  const auto rows = shape("marker-edge = west\n###\nM##\n");
  const planner::Swarm rowsSwarm(rows, eager(), 1);
  const auto v = planner::verifyRobots(rowsSwarm, options);
  REQUIRE(v.verdict == verifier::Verdict::Counterexample);
  REQUIRE(v.counterexample);
  CHECK(v.counterexample->kind == planner::RobotProperty::Blocked);
  // The paper's 1C on the same design is correct.
  const planner::Swarm paper(rows, geometry::Algorithm::A1C, 1);
  CHECK(planner::verifyRobots(paper, options).verdict == verifier::Verdict::Correct);
}
