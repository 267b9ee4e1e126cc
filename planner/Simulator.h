#pragma once
// The multi-robot simulator: the robot step machines of planner/ driven by a seeded
// random scheduler. Contract shared by `cairn simulate`, `cairn fig7` and bench/bench_simulate.
// (The definitions of the step machines and of every counter are in planner/README.md.)

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/Algorithm.h"
#include "geometry/ShapeMap.h"
#include "planner/SwarmView.h"

namespace cairn::planner {

// SPEC §5: collision handling is explicit and selectable; reports name it (toString below).
struct CollisionSemantics {
  bool shareSites = true;    // robots may stand on one site (pass each other); else one waits
  bool dropOnRobot = false;  // a block may be dropped on a site another robot stands on
  // Robots that all want one site (they share it), and Alg 2 robots whose row-lock requests for
  // one run are both out: false, the lowest id attaches (the others back off or are refused);
  // true, whichever acts first attaches (the others back off, or recheck the site when they
  // act). The second makes robot ids play no part, so that the robot-level search may merge
  // states equal up to a permutation of robots (planner/RobotVerifier.h).
  bool firstWins = false;
};
// e.g. "share-sites, no-drop-on-robot"; ", first-wins" is appended when it is set
std::string toString(const CollisionSemantics& c);

struct FaultOptions {
  double miscountRate = 0;  // per perimeter step: the robot miscounts a block or a turn
  double dropRate = 0;      // per attachment: the attachment fails (the block is kept)
  int robotLoss = 0;        // robots removed during the run
  // The tick at which they are removed; 0: when half of the design's blocks are attached.
  std::uint64_t robotLossTick = 0;
};

struct RobotAlgorithmInfo;

struct SimulationOptions {
  geometry::Algorithm algorithm = geometry::Algorithm::A1A;
  // Any registered algorithm (planner/RobotAlgorithms.h) instead of the paper's `algorithm`.
  const RobotAlgorithmInfo* algorithmInfo = nullptr;
  int robots = 10;
  std::uint64_t seed = 1;
  CollisionSemantics collisions;
  FaultOptions faults;
  bool alg2Literal = false;    // Alg 2: the literal protocol `alg2` instead of `alg2-fixed`
  int travelTicks = 1;         // ticks from leaving the structure (or the start) to arriving
  std::uint64_t maxTicks = 0;  // 0: a bound derived from the design (planner/README.md)
  // Called with the state every snapshotEvery ticks (and at the end) when set and nonzero.
  std::function<void(const SwarmView&)> snapshot;
  std::uint64_t snapshotEvery = 0;
  // Called every 64 ticks with the tick and the blocks in place (the marker's included), for a
  // progress line; it must be cheap, the run waits for it.
  std::function<void(std::uint64_t tick, std::size_t blocks)> progress;
};

// Why a run stopped. Filled: every design site holds a block but some lie outside (faults);
// Stalled: faults and no attachment for long; DeadEnd: no site is attachable; Error: the caller
// caught the simulator's logic_error.
enum class RunEnd { Running, Complete, Filled, Stalled, NoRobots, Deadlock, DeadEnd, TickLimit,
                    Interrupted, Error };
// "complete", "tick-limit", ...: the JSON name.
std::string_view toString(RunEnd e);

struct RunResult {
  std::uint64_t seed = 0;
  std::uint64_t steps = 0;     // perimeter steps of all robots (moves, not attachments)
  std::uint64_t maxSites = 0;  // max over ticks of the sites where attachment is permitted
  std::uint64_t blocksAttached = 0;
  std::uint64_t messages = 0;    // inter-block messages (Alg 2)
  std::uint64_t lostRobots = 0;  // 1B
  std::uint64_t ticks = 0;
  bool complete = false;                // the final structure equals the design
  std::uint64_t misplaced = 0;          // blocks attached outside the design (faults)
  std::uint64_t missing = 0;            // design sites left empty at the end
  std::uint64_t failedAttachments = 0;  // --drop-rate
  std::uint64_t corrections = 0;        // position estimates corrected from labels/blocks
  std::uint64_t removedRobots = 0;      // --robot-loss
  std::uint64_t lockConflicts = 0;      // Alg 2: row-lock requests refused by the id rule
  // Robots that backed off to the cache: a block was dropped on them (drop-on-robot), or they
  // shared a site they all wanted and a lower id took it.
  std::uint64_t displacedRobots = 0;
  RunEnd end = RunEnd::Running;  // why the run stopped, for callers to branch on
  std::string endReason;  // the same in words: "complete", "tick limit (500)", ...
  bool interrupted = false;  // stopped by verifier/Interrupt.h, not by the simulation
};

// Whether any fault is switched on (a run without faults must end with the design).
bool anyFaults(const FaultOptions& f);

// The tick limit used when SimulationOptions::maxTicks is 0 (planner/README.md derives it).
std::uint64_t defaultMaxTicks(const geometry::ShapeMap& design, int travelTicks);

// One run. Deterministic for (design, options): the same seed gives the same result.
// \pre the design is valid for options.algorithm (the caller validates it)
// Throws std::logic_error("seed S: ...") when a run without faults ends with a structure other
// than the design for a reason the semantics do not explain (planner/README.md): a bug.
RunResult simulateRun(const geometry::ShapeMap& design, const SimulationOptions& options);

// `count` runs of simulateRun, run i with seed options.seed + i. An interrupt request
// (verifier/Interrupt.h) stops before the next run, so fewer results come back; the last one may
// itself be cut short (its `interrupted`). `beforeRun(i, options)`, when set, adjusts run i's
// options first (its snapshot callback) and may report progress.
std::vector<RunResult> simulateRuns(
    const geometry::ShapeMap& design, SimulationOptions options, int count,
    const std::function<void(int, SimulationOptions&)>& beforeRun = {});

}  // namespace cairn::planner
