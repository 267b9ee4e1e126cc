#include "planner/Simulator.h"

#include <algorithm>
#include <bit>
#include <numeric>
#include <random>
#include <stdexcept>

#include "planner/RobotAlgorithms.h"
#include "planner/Swarm.h"
#include "planner/protocols/RobotProtocol.h"
#include "verifier/Interrupt.h"
#include "verifier/RuleSet.h"

namespace cairn::planner {
namespace {

// Uniform draws defined here rather than through <random>'s distributions, whose algorithms the
// standard leaves to the library: the same seed gives the same run with any standard library.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, n). \pre n > 0 (the modulo bias is below 2^-40 for n < 2^24).
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(engine_() % n); }
  // Uniform in [0, 1).
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  bool chance(double p) { return p > 0 && unit() < p; }
  template <class T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[below(i)]);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace

std::string toString(const CollisionSemantics& c) {
  return std::string(c.shareSites ? "share-sites" : "wait") + ", " +
         (c.dropOnRobot ? "drop-on-robot" : "no-drop-on-robot") +
         (c.firstWins ? ", first-wins" : "");
}

bool anyFaults(const FaultOptions& f) {
  return f.miscountRate > 0 || f.dropRate > 0 || f.robotLoss > 0;
}

std::string_view toString(RunEnd e) {
  switch (e) {
    case RunEnd::Running: return "running";
    case RunEnd::Complete: return "complete";
    case RunEnd::Filled: return "filled-with-misplaced";
    case RunEnd::Stalled: return "stalled";
    case RunEnd::NoRobots: return "no-robots";
    case RunEnd::Deadlock: return "deadlock";
    case RunEnd::DeadEnd: return "dead-end";
    case RunEnd::TickLimit: return "tick-limit";
    case RunEnd::Interrupted: return "interrupted";
    case RunEnd::Error: return "error";
  }
  return "?";
}

std::uint64_t defaultMaxTicks(const geometry::ShapeMap& design, int travelTicks) {
  // One robot alone attaches every block: per block it travels, walks at most one tour of the
  // outer contour to establish its position and at most two more until it attaches (Alg 1:
  // once seen-row-start is set it attaches within one tour). A contour has at most 4|S| poses.
  const std::uint64_t n = design.size();
  const std::uint64_t contour = 4 * n + 4;
  return n * (static_cast<std::uint64_t>(travelTicks) + 3 * contour + 2) + 100;
}

RunResult simulateRun(const geometry::ShapeMap& design, const SimulationOptions& options) {
  SwarmOptions so;
  so.collisions = options.collisions;
  so.alg2Literal = options.alg2Literal;
  so.travelTicks = options.travelTicks;
  const RobotAlgorithmInfo& algorithm =
      options.algorithmInfo ? *options.algorithmInfo : robotAlgorithm(options.algorithm);
  const Swarm swarm(design, algorithm, options.robots, so);
  Random random(options.seed);
  Swarm::State state = swarm.initial();
  SwarmCounters counters;
  RunResult result;
  result.seed = options.seed;
  const std::uint64_t maxTicks =
      options.maxTicks ? options.maxTicks : defaultMaxTicks(design, options.travelTicks);
  const FaultOptions& faults = options.faults;
  bool lossDone = faults.robotLoss <= 0;
  const std::size_t halfBlocks = (design.size() + 1) / 2;

  const auto snapshot = [&](std::uint64_t tick) {
    if (!options.snapshot) return;
    SwarmView v = swarm.view(state);
    v.tick = tick;
    v.caption = algorithm.name + ", tick " +
                std::to_string(tick) + ", " + std::to_string(swarm.blocks(state)) + " of " +
                std::to_string(design.size()) + " blocks";
    options.snapshot(v);
  };
  if (options.snapshotEvery) snapshot(0);

  // With faults, robots may circle for ever (a 1A robot whose count is off, or the marker's
  // edge covered by a misplaced block): a run stops when no block was attached for as long as a
  // robot that knows its position needs at most (travel, locate, two tours; README).
  const std::uint64_t stallTicks =
      static_cast<std::uint64_t>(options.travelTicks) + 4 * (4 * design.size() + 4) + 10;
  std::uint64_t lastProgress = 0;
  std::size_t lastBlocks = 1;
  std::vector<std::size_t> order(swarm.robots());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::uint64_t tick = 0;
  while (result.end == RunEnd::Running) {
    if (verifier::interruptRequested()) {
      result.interrupted = true;
      result.end = RunEnd::Interrupted;
      result.endReason = "interrupted";
      break;
    }
    if (tick >= maxTicks) {
      result.end = RunEnd::TickLimit;
      result.endReason = "tick limit (" + std::to_string(maxTicks) + ")";
      break;
    }
    ++tick;
    if (!lossDone &&
        (faults.robotLossTick ? tick >= faults.robotLossTick : swarm.blocks(state) >= halfBlocks)) {
      std::vector<std::size_t> alive;
      for (std::size_t r = 0; r < state.robots.size(); ++r)
        if (state.robots[r].phase != RobotPhase::Removed) alive.push_back(r);
      random.shuffle(alive);
      const std::size_t n = std::min<std::size_t>(alive.size(), faults.robotLoss);
      for (std::size_t i = 0; i < n; ++i) {
        state.robots[alive[i]].phase = RobotPhase::Removed;
        state.robots[alive[i]].flags = 0;  // nothing the protocol kept for it stays out
      }
      result.removedRobots = n;
      lossDone = true;
    }
    random.shuffle(order);
    bool acted = false, travelling = false;
    for (std::size_t r : order) {
      RobotState& robot = state.robots[r];
      Swarm::Choice choice;
      if (robot.phase == RobotPhase::Away) {
        if (robot.counter > 1) {
          --robot.counter;
          travelling = true;
          continue;
        }
        robot.counter = 0;
        const std::size_t poses = swarm.arrivalPoses(state).size();
        if (poses == 0) continue;  // waits at the cache for room
        choice.arrival = random.below(poses);
      } else if (robot.atStructure()) {
        // Drawn for every step, used only where they apply (a move, an attachment).
        if (random.chance(faults.miscountRate)) choice.slip = random.below(2) ? 1 : -1;
        choice.dropFails = random.chance(faults.dropRate);
      } else {
        continue;
      }
      acted |= swarm.step(state, r, choice, &counters, nullptr);
      if (swarm.complete(state)) break;
    }
    result.maxSites = std::max<std::uint64_t>(result.maxSites, swarm.permittedSites(state));
    if (options.snapshotEvery && tick % options.snapshotEvery == 0) snapshot(tick);
    if (options.progress && tick % 64 == 0) options.progress(tick, swarm.blocks(state));

    const std::size_t placed = swarm.blocks(state) - state.misplaced.size();
    if (swarm.blocks(state) != lastBlocks) {
      lastBlocks = swarm.blocks(state);
      lastProgress = tick;
    }
    if (swarm.complete(state)) {
      result.end = RunEnd::Complete;
      result.endReason = "complete";
    } else if (placed == design.size()) {
      result.end = RunEnd::Filled;
      result.endReason = "every design site holds a block, " +
                         std::to_string(state.misplaced.size()) + " misplaced outside";
    } else if (anyFaults(faults) && tick - lastProgress > stallTicks) {
      result.end = RunEnd::Stalled;
      result.endReason = "stalled: no block attached in " + std::to_string(stallTicks) + " ticks";
    } else if (std::none_of(state.robots.begin(), state.robots.end(), [](const RobotState& o) {
                 return o.phase == RobotPhase::Away || o.atStructure();
               })) {
      result.end = RunEnd::NoRobots;
      result.endReason = "no robot left (lost or removed)";
    } else if (!acted && !travelling) {
      result.end = RunEnd::Deadlock;
      result.endReason = "deadlock: every robot at the structure waits for another";
    } else if (state.misplaced.empty() && !swarm.anySitePermitted(state)) {
      result.end = RunEnd::DeadEnd;
      result.endReason =
          "dead end: no site is attachable (" +
          swarm.protocol().ruleSetName() + ")";
    }
  }
  if (options.snapshotEvery && tick % options.snapshotEvery != 0) snapshot(tick);

  result.ticks = tick;
  result.steps = counters.steps;
  result.blocksAttached = counters.blocksAttached;
  result.messages = counters.messages;
  result.lostRobots = counters.lostRobots;
  result.misplaced = state.misplaced.size();
  result.failedAttachments = counters.failedAttachments;
  result.corrections = counters.corrections;
  result.lockConflicts = counters.lockConflicts;
  result.displacedRobots = counters.displacedRobots;
  result.complete = swarm.complete(state);
  std::size_t placed = 0;
  for (verifier::Word w : state.structure) placed += static_cast<std::size_t>(std::popcount(w));
  result.missing = design.size() - placed;

  // Without faults only these endings other than the design are explained: the dead end of a
  // protocol whose rule set is a known-unsafe baseline (the literal Alg 2, docs/
  // rules-alg1-alg2.md), a deadlock of waiting robots (wait semantics), and a tick limit the
  // caller chose.
  const verifier::RuleSetInfo* ruleSet = verifier::findRuleSet(swarm.protocol().ruleSetName());
  const bool explained = result.interrupted ||
                         (result.end == RunEnd::DeadEnd && ruleSet != nullptr && ruleSet->baseline) ||
                         result.end == RunEnd::Deadlock ||
                         (options.maxTicks != 0 && result.end == RunEnd::TickLimit);
  if (!result.complete && !anyFaults(faults) && !explained)
    throw std::logic_error("seed " + std::to_string(options.seed) + ": algorithm " +
                           algorithm.name +
                           " ended without faults with " + std::to_string(result.missing) +
                           " design sites empty and " + std::to_string(result.misplaced) +
                           " blocks misplaced: " + result.endReason);
  return result;
}

std::vector<RunResult> simulateRuns(const geometry::ShapeMap& design, SimulationOptions options,
                                    int count,
                                    const std::function<void(int, SimulationOptions&)>& beforeRun) {
  const std::uint64_t first = options.seed;
  std::vector<RunResult> results;
  for (int i = 0; i < count; ++i) {
    options.seed = first + static_cast<std::uint64_t>(i);
    if (beforeRun) beforeRun(i, options);
    if (verifier::interruptRequested()) break;
    results.push_back(simulateRun(design, options));
  }
  return results;
}

}  // namespace cairn::planner
