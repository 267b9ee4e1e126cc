#pragma once
// Robot-level verification for any number of robots (`verify --robots any`): one proof that
// holds for every count K, where planner/RobotVerifier.h proves one K at a time and its state
// space multiplies with every robot added. The argument is in docs/robots-any.md.
//
// The abstraction keeps the shared state exactly (the attached blocks and the blocks' protocol
// state, Alg 2's faces) and, per shared state G, the set L(G) of local states (phase, pose,
// flags) that some robot may be in while the world is G. A robot in any state of L(G) may take
// any of its steps, computed by the real step machine (planner/Swarm.h) beside one companion
// robot in any state of L(G) that the step may read (RobotProtocol::mayReadRobot), with either
// robot the lower id, or beside none. A step that only moves or asks adds the robot's new state
// to L(G); an attachment leads to G' = G plus the block, and L(G') receives every state of L(G)
// but those standing on the attached site (they back off to the cache) and the two robots' new
// states. Every shared state is a layer (its blocks), so L(G) is complete before G's
// attachments are taken.
//
// - Safety: every concrete state of every K has its world among the G reached and each robot's
//   state in L(G) (the simulation of docs/robots-any.md), so if no G reached has a misplaced
//   block, a blocked or a trapped site, none does for any K.
// - The design can still be finished (from every reachable state a complete one is reachable,
//   as verifyRobots decides for one K): argued for share-sites collisions and the paper's
//   memoryless algorithms (1A, 1C, 2 either protocol) from a solo check: from every state of
//   L(G) a robot alone on G attaches within finitely many steps. The lowest-id robot at the
//   structure is then never kept waiting for good (docs/robots-any.md), so some block is always
//   attached next. For 1B the check follows the robot that attached the last block instead
//   (the others may get lost): from every state it may be in, alone it attaches whatever the
//   adversary answers its memory questions. Under wait collisions a robot may be held behind
//   others: for 1A, 1C and 2 (whose steps read the others only through the wait and Alg 2's
//   row locks) the run also checks that no robots can wait for each other in a cycle (a cycle
//   of their perimeter moves short enough for the robots that may stand at the structure), and
//   then some robot can always be run to an attachment. For 1B under wait it checks as well
//   that every robot's solo run ends (it attaches or is lost, whatever the adversary answers),
//   so that the robots at the structure can be run until one attaches or none is left, and
//   then the robot that attached last arrives alone. For another algorithm only safety is
//   proved and the run is `incomplete` (limit `engine`) with the reason; a possible cycle of
//   waiting robots is replayed as below.
//
// Where the abstraction finds an unsafe G, a state whose solo run never attaches or a possible
// cycle of waiting robots, that may be an artefact of the abstraction, so it is never reported
// as such: the exact search is run for K = 1, 2, ... up to AnyRobotsOptions::replayRobots (each
// within its own memory cap), and the first K with a counterexample gives the verdict, printed with
// that K. If none has one, or a replay stops at its cap, the run is `incomplete`, limit `engine`.
//
// Robots that remember (1B's label maps): a local state also holds the robot's part of the
// memory summary that `--abstract-memory` keeps (RobotProtocol::summarizeMemory), and where a
// step reads the memory (RobotProtocol::memoryQuestions) the adversary gives every answer, so
// the abstract behaviours include those of every K's memories (docs/robots-any.md).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "geometry/ShapeMap.h"
#include "planner/InterleavingSearch.h"
#include "planner/RobotAlgorithms.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"

namespace cairn::planner {

// The limits as InterleavingOptions has them, but maxStates bounds the shared states (worlds)
// and `threads` is not used (one thread); the replays by the exact search take them as they are
// (the time limit is what is left of it).
// One robot's local state in the abstraction: its phase, pose and flags, and for a protocol
// whose robots remember, its part of Swarm::State::robotMemory as the memory abstraction summarizes
// it (RobotProtocol::summarizeMemory; empty for memoryless robots).
struct AnyRobotsLocal {
  RobotState robot;
  std::vector<verifier::Word> memory;
  friend bool operator==(const AnyRobotsLocal&, const AnyRobotsLocal&) = default;
};

struct AnyRobotsOptions : InterleavingOptions {
  // The counts whose exact search may replay what the abstraction found: 1 .. replayRobots.
  std::size_t replayRobots = 4;
  // The memory each replay may take beyond what the process holds when it starts (the run's
  // maxMemoryBytes bounds it too); 0: the run's limit alone. An exact search of 4 robots can
  // need gigabytes where the abstraction needed megabytes, so a replay that reaches this cap
  // stops, and the run is `incomplete` (limit `engine`) with the reason.
  std::uint64_t replayMemoryBytes = std::uint64_t{2} << 30;
  // Called with each shared state reached (its world; the robot slots are not meaningful) and
  // its local states L(G) once they are complete (the tests hold them against the states
  // of a concrete count).
  std::function<void(const Swarm::State&, const std::vector<AnyRobotsLocal>&)> onShared;
};

// "" when the abstraction applies to the algorithm, else why not (every registered algorithm
// is covered today: robots that remember through their memory summary).
std::string anyRobotsObstacle(const Swarm& swarm);

// Verifies `design` under `algorithm` for every number of robots. The result's `anyRobots` holds
// the abstraction's counts; `states` counts its abstract states (shared state, local state) and
// `transitions` the robot steps computed, unless the verdict is a counterexample, whose counts
// and trace are those of the exact search with anyRobots->robotsInCounterexample robots.
// Throws std::invalid_argument where Swarm does (the design does not suit the algorithm) and
// std::length_error where verifyRobots does.
RobotVerification verifyAnyRobots(const geometry::ShapeMap& design,
                                  const RobotAlgorithmInfo& algorithm, const SwarmOptions& swarm,
                                  const AnyRobotsOptions& options);

}  // namespace cairn::planner
