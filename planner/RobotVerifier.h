#pragma once
// Robot-level verification (SPEC §5): the robot step machines of planner/Swarm.h
// driven by the exhaustive interleaving scheduler (planner/InterleavingSearch.h) instead of a
// random one. Every interleaving of K robots' single steps (arrivals, perimeter moves, lock
// requests, attachments; not atomic trips) from every robot at the cache is explored, and on
// every reachable state:
//
// - misplaced: no block lies outside the design;
// - blocked / trapped (SPEC §3, verifier/DesignMasks.h on the state's structure): no design site
//   still empty has blocks on two opposite sides or is cut off from the outside;
// - dead_end: a complete state (structure == design) is reachable from it ("EF complete"),
//   decided by backward reachability over the whole explored graph. A state where no robot can
//   act and the design is unfinished (a deadlock) is the simplest dead end; robots walking round
//   forever with no way to finish is the other kind.
//
// Fairness: "EF complete from every reachable state" (AG EF complete) is what a fair scheduler
// needs. On a finite state space it holds exactly when a scheduler that picks every enabled
// step with positive probability (the simulator's) completes the design with probability 1, and
// it rules out every deadlock. It does not promise completion under every weakly fair schedule
// (one robot may be starved of useful steps forever while others circle); no robot-level
// property can without a fairness model of the hardware, and the counterexamples are the cases
// where even the best schedule from some reachable state cannot finish.
//
// Complete states are goals and are not expanded. Counts are totals over the reachable states
// unless a limit stopped the search.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "planner/InterleavingSearch.h"
#include "planner/Swarm.h"
#include "planner/SwarmView.h"
#include "verifier/Explorer.h"
#include "verifier/SearchTypes.h"

namespace cairn::planner {

// The properties of a robot-level state, as JSON names them: the verifier's three (SPEC §3,
// dead_end read as "cannot reach completion") plus misplaced.
enum class RobotProperty : std::uint8_t { DeadEnd, Blocked, Trapped, Misplaced };
inline constexpr std::size_t kRobotProperties = 4;
// "dead_end", "blocked", "trapped", "misplaced"
std::string_view toString(RobotProperty p);

struct RobotCounterexample {
  RobotProperty kind = RobotProperty::DeadEnd;
  bool deadlock = false;  // dead_end: no robot can act in the final state
  // dead_end: no block can be attached any more from the final state (a deadlock, or robots
  // walking round forever); the trace then shows the whole failed build.
  bool stuck = false;
  // The number of steps after which the design could no longer be finished along this trace
  // (0: not even from the initial state); empty when the search did not finish.
  std::optional<std::size_t> noReturnStep;
  std::vector<std::pair<std::size_t, std::size_t>> path;  // (robot, choice) per step
  std::vector<std::string> steps;                         // Swarm's label of each step
  std::vector<geometry::Cell> trace;  // the attachments, in order, marker-relative
  // The blocked site and its two opposite blocks; the trapped sites; the misplaced blocks; for a
  // dead end, the design sites still empty.
  std::vector<geometry::Cell> cells;
  Swarm::State state;  // the violating state
  SwarmView view;      // ... drawn (its design pointer is the verified Swarm's)
};

// Counts over robot-level states.
struct RobotCounts {
  std::uint64_t states = 0;
  std::uint64_t transitions = 0;
  std::uint64_t completeStates = 0;
  std::uint64_t deadlocks = 0;  // incomplete states where no robot can act
  std::uint64_t stuck = 0;      // incomplete states from which no block is ever attached again
  // States violating each RobotProperty. dead_end is exact only when the search finished
  // (RobotVerification::livenessChecked); otherwise it counts the deadlocks found, which are
  // dead ends for sure.
  std::array<std::uint64_t, kRobotProperties> violations{};
  friend bool operator==(const RobotCounts&, const RobotCounts&) = default;
};

// Robot symmetry (verifyRobots' `symmetry`): whether it was applied, why not, and the counts of
// the states stored, one per class of states equal up to a permutation of robot ids.
struct RobotSymmetry {
  bool applied = false;
  std::string reason;  // when not applied: why the robots are not interchangeable
  RobotCounts stored;  // when applied
};

// The memory abstraction's own counts (planner/MemoryAbstraction.h), when it was used; each
// abstract state counted with its orbit under robot symmetry.
struct RobotMemoryAbstraction {
  std::uint64_t sharedAnswers = 0;    // the game's sets of answers to shared questions (edges)
  std::uint64_t unsafeStates = 0;     // abstract states with a misplaced, blocked or trapped site
  std::uint64_t undecidedStates = 0;  // abstract states the scheduler cannot force to completion
};

// The abstraction for any number of robots (planner/AnyRobotsSearch.h), when it was used.
struct AnyRobotsAbstraction {
  // Shared states: a structure with the blocks' protocol state (Alg 2's faces), each reached by
  // some number of robots.
  std::uint64_t sharedStates = 0;
  // Abstract states: (shared state, local state some robot may be in there) pairs.
  std::uint64_t localStates = 0;
  std::uint64_t largestLocalSet = 0;  // the most local states of one shared state
  std::uint64_t steps = 0;            // robot steps computed, each beside one companion or none
  bool safetyProved = false;          // no reachable shared state is unsafe, for every K
  bool livenessProved = false;        // ... and the design can be finished from every state
  std::string fairness;  // the scheduler the liveness argument assumes (docs/robots-any.md)
  std::string reason;    // why the abstraction did not decide, when it did not
  // The concrete count whose exact search (verifyRobots) gave the counterexample; 0 if none.
  std::size_t robotsInCounterexample = 0;
  // The counts tried to replay what the abstraction found, each with its verdict, in order.
  std::vector<std::pair<std::size_t, std::string>> replays;
};

// Robot symmetry is computed for at most this many robots (orbit sizes up to 8! = 40320).
inline constexpr std::size_t kMaxSymmetricRobots = 8;

// "" when the robots of `swarm` are interchangeable (renumbering them maps steps to steps), else
// why not.
std::string robotSymmetryObstacle(const Swarm& swarm);

// The counts (RobotCounts) are of the states and transitions the stored ones stand for: with
// robot symmetry, each stored state counted with its orbit, so they are the counts without it.
struct RobotVerification : RobotCounts {
  std::string rules;  // "robots:1A", "robots:2" (alg2-fixed), "robots:2-literal"
  verifier::Verdict verdict = verifier::Verdict::Incomplete;
  std::size_t robots = 0;
  std::string algorithm;   // "1A", ...
  std::string collisions;  // toString(CollisionSemantics)
  std::string protocol;    // Swarm::protocolName()
  bool reduced = false;  // states merged by the stored encoding (see verifyRobots)
  unsigned threads = 1;  // expansion threads
  std::uint64_t storedStates = 0;      // the states stored (one per orbit under symmetry)
  std::uint64_t storedStateBytes = 0;  // their encodings, together
  bool livenessChecked = false;
  std::size_t depth = 0;  // the longest shortest path (BFS depth) explored
  verifier::Limit limit = verifier::Limit::None;
  std::uint64_t peakMemoryBytes = 0;
  double seconds = 0;
  std::optional<RobotCounterexample> counterexample;
  std::optional<RobotSymmetry> symmetry;  // asked for
  std::optional<RobotMemoryAbstraction> abstraction;  // verifyRobotsWithoutMemory's run
  std::optional<AnyRobotsAbstraction> anyRobots;      // verifyAnyRobots' run: "robots": "any"
};

// "robots:" + the algorithm ("1A", "1B", "1C", "2"; "2-literal" for the literal protocol).
std::string robotRulesName(const Swarm& swarm);

// The answer of a search of `swarm` that the system refused memory (std::bad_alloc) before it
// reached any limit of its own: incomplete with limit memory, and the fields that describe the
// run (rules, robots, algorithm, collisions, protocol, reduced, threads, robot symmetry) as the
// search itself reports them. `withoutMemory`: verifyRobotsWithoutMemory's run; `distributed`:
// verifyRobotsDistributed's (one thread a rank).
RobotVerification refusedMemoryVerification(const Swarm& swarm, const InterleavingOptions& options,
                                            bool symmetry, bool withoutMemory, bool distributed);

// Explores every interleaving of `swarm`'s robots. Throws std::length_error when the design is
// too large for the property masks (verifier/DesignMasks.h). The counterexample is the shortest
// trace to a state violating misplaced, blocked or trapped if there is one; else the shortest to
// a stuck dead end (no block is ever attached again: the failed build to its end); else the
// shortest to a dead end. A limit that stops the search first gives `incomplete`, unless a violation
// that needs no more states (a safety violation or a deadlock) was found by then.
// `reduce`: merge states that differ only in fields no robot reads again (RobotVerifier.cpp,
// StoredSwarm); the verdict is the same, the state count smaller. false explores Swarm's own
// states (the tests compare the two).
// `symmetry`: also merge states equal up to a permutation of robot ids, when the robots are
// interchangeable (robotSymmetryObstacle); the verdict and the counts are the same (each stored
// state counts for its orbit), the states stored fewer, and the counterexample a shortest one
// (possibly another of the same length, with other robot ids). Implies `reduce`.
// States are stored in a few bits a field (about 2-3 bytes a robot; storedStateBytes).
RobotVerification verifyRobots(const Swarm& swarm, const InterleavingOptions& options,
                               bool reduce = true, bool symmetry = false);

}  // namespace cairn::planner
