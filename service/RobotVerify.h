#pragma once
// Robot-level verification (SPEC §5) as a request runs it, for `verify --robots` and the Python
// module's verify_robots: the robot algorithm and its collision semantics by name, the checks of
// option combinations, the swarm on the design, and the search that the options choose (every
// interleaving of K robots, planner/RobotVerifier.h; its memory abstraction,
// planner/MemoryAbstraction.h; the distributed driver, planner/DistributedRobotSearch.h; or the
// abstraction for any number of robots, planner/AnyRobotsSearch.h). The result is what
// reports/RobotVerifyReport.h renders.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "geometry/ShapeMap.h"
#include "planner/DistributedRobotSearch.h"
#include "planner/RobotAlgorithms.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"
#include "verifier/Communicator.h"
#include "verifier/SearchTypes.h"

namespace cairn::service {

// What `verify FILE --robots K|any --algorithm A ...` asks for, the options as given.
struct RobotVerifyRequest {
  std::string file;        // the design's name in messages
  std::string algorithm;   // --algorithm; \pre not empty (a front end says what is missing)
  int robots = 1;          // --robots K, K >= 1 (1 with anyRobots)
  bool anyRobots = false;  // --robots any
  std::string collisions;  // --collisions share|wait, empty: the algorithm's default
  bool dropOnRobot = false;
  std::string ties;  // --ties lowest-id|first, empty: lowest-id
  bool alg2Literal = false;
  bool abstractMemory = false;
  bool symmetry = false;
  std::uint64_t maxStates = 0;
  std::string maxMemory;  // --max-memory as typed; empty: the default share of the machine
  double timeLimit = 0;
  unsigned threads = 0;  // 0: the default (service/ExplicitVerify.h's searchThreads)
  // --mpi: the ranks' communicator (null without --mpi), and how many ranks share this machine
  // (the default memory share is divided among them; --max-memory is per rank).
  verifier::Communicator* comm = nullptr;
  unsigned ranksOnThisMachine = 1;
  // Called on the searching thread with the search's progress; the front end paces what it
  // shows. `anyRobots` tells which search reports.
  std::function<void(const verifier::SearchProgress&)> progress;
};

// What the run found, with the swarm it searched (the documents draw its states). The swarm is
// held by pointer: its protocol refers to it, so it must not move when the result does.
struct RobotVerifyRun {
  std::unique_ptr<const planner::Swarm> swarm;
  planner::RobotVerification verification;
  planner::DistributedRobotStats cost;  // with comm: how the ranks shared the search
  // For a run a budget stopped, the options that may finish it (reports::robotAlternatives);
  // empty for --robots any, whose documents name none.
  std::vector<std::string> instead;
};

// The checks of a request that need no design, in the order `verify` makes them: the algorithm
// by name, the options it takes, and the combinations no search honours (each an InputError
// naming the option). Returns the algorithm.
const planner::RobotAlgorithmInfo& checkRobotRequest(const RobotVerifyRequest& request);

// Runs the request on `design` (read, its marker moved and validated by the front end):
// checkRobotRequest, the cell limit, the swarm (an algorithm that cannot take the design is an
// InputError of the file, as is a design too large for the search), then the search the options
// choose. When the system refuses memory before any limit the answer is still a result, the
// incomplete run the search would have described; except with a communicator of several ranks,
// where std::bad_alloc propagates (the caller must stop every rank). Other exceptions propagate.
RobotVerifyRun robotVerify(const RobotVerifyRequest& request, const geometry::ShapeMap& design);

}  // namespace cairn::service
