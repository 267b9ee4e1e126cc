#include "service/RobotVerify.h"

#include <memory>
#include <stdexcept>

#include "geometry/InputError.h"
#include "planner/AnyRobotsSearch.h"
#include "planner/MemoryAbstraction.h"
#include "reports/RobotVerifyReport.h"
#include "service/DesignInput.h"
#include "service/ExplicitVerify.h"
#include "service/Lookups.h"
#include "verifier/DesignMasks.h"

namespace cairn::service {

const planner::RobotAlgorithmInfo& checkRobotRequest(const RobotVerifyRequest& r) {
  const planner::RobotAlgorithmInfo& algorithm = robotAlgorithmByName(r.algorithm);
  if (r.alg2Literal && !algorithm.hasLiteralProtocol())
    throw InputError("--alg2-literal", 0, 0, "applies to --algorithm 2 only");
  if (r.abstractMemory && r.comm != nullptr)
    throw InputError("--abstract-memory", 0, 0, "cannot be combined with --mpi");
  if (r.anyRobots && (r.abstractMemory || r.comm != nullptr || r.symmetry))
    throw InputError("--robots", 0, 0,
                     "any: the abstraction for any number of robots cannot be combined with "
                     "--abstract-memory, --mpi or --symmetry");
  // The collision names are checked here too, before the design is read.
  (void)collisionsFor(algorithm, r.collisions, r.dropOnRobot, r.ties);
  return algorithm;
}

RobotVerifyRun robotVerify(const RobotVerifyRequest& r, const geometry::ShapeMap& design) {
  const planner::RobotAlgorithmInfo& algorithm = checkRobotRequest(r);
  planner::SwarmOptions swarmOptions;
  swarmOptions.collisions = collisionsFor(algorithm, r.collisions, r.dropOnRobot, r.ties);
  swarmOptions.alg2Literal = r.alg2Literal;
  checkCellLimit(r.file, design, verifier::kMaxVerifierCells, "robot-level verification");

  RobotVerifyRun run;
  try {
    run.swarm = std::make_unique<const planner::Swarm>(design, algorithm, r.robots, swarmOptions);
  } catch (const std::invalid_argument& e) {
    throw InputError(r.file, 0, 0, std::string("algorithm ") + r.algorithm + ": " + e.what());
  }
  const planner::Swarm& swarm = *run.swarm;
  if (r.abstractMemory) {
    if (const std::string why = planner::memoryAbstractionObstacle(swarm); !why.empty())
      throw InputError("--abstract-memory", 0, 0, why);
  }
  planner::InterleavingOptions search;
  search.maxStates = r.maxStates;
  search.maxMemoryBytes =
      rankMemoryLimit(r.maxMemory, r.comm != nullptr ? r.ranksOnThisMachine : 1);
  search.timeLimitSeconds = r.timeLimit;
  search.threads = searchThreads(r.threads);
  search.progress = r.progress;

  if (r.anyRobots) {
    planner::AnyRobotsOptions any;
    static_cast<planner::InterleavingOptions&>(any) = search;
    try {
      run.verification = planner::verifyAnyRobots(design, algorithm, swarmOptions, any);
    } catch (const std::length_error& e) {
      throw InputError(r.file, 0, 0, e.what());
    }
    return run;
  }

  const bool spread = r.comm != nullptr && r.comm->size() > 1;
  try {
    if (r.comm != nullptr) {
      planner::DistributedRobotOptions d;
      d.comm = r.comm;
      run.verification =
          planner::verifyRobotsDistributed(swarm, search, true, r.symmetry, d, &run.cost);
    } else if (r.abstractMemory) {
      run.verification = planner::verifyRobotsWithoutMemory(swarm, search, r.symmetry);
    } else {
      run.verification = planner::verifyRobots(swarm, search, true, r.symmetry);
    }
  } catch (const std::length_error& e) {
    // Every rank refuses the design alike, before any exchange.
    throw InputError(r.file, 0, 0, e.what());
  } catch (const std::bad_alloc&) {
    // One rank out of memory would leave the others waiting in a collective: the caller stops
    // them all.
    if (spread) throw;
    // The system refused memory before the limit was reached: still an answer, describing the
    // run as the search would have.
    run.verification = planner::refusedMemoryVerification(swarm, search, r.symmetry,
                                                          r.abstractMemory, r.comm != nullptr);
  }
  run.instead = reports::robotAlternatives(run.verification, swarm, r.abstractMemory, r.symmetry);
  return run;
}

}  // namespace cairn::service
