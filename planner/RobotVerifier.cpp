#include "planner/RobotVerifier.h"

#include <algorithm>
#include <bit>
#include <iterator>
#include <span>
#include <stdexcept>
#include <tuple>

#include "geometry/EnumNames.h"
#include "planner/RobotAlgorithms.h"
#include "planner/RobotSearchParts.h"
#include "planner/protocols/RobotProtocol.h"
#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"

namespace cairn::planner {

using geometry::Cell;
using verifier::CellBits;
using verifier::DesignMasks;

namespace detail {

// The cells that explain `kind` in state s.
std::vector<Cell> explanationOf(const Swarm& swarm, const DesignMasks& masks,
                                const Swarm::State& s, RobotProperty kind) {
  const auto& design = swarm.design();
  CellBits<verifier::kMaxWords> p;
  for (std::size_t i = 0; i < s.structure.size(); ++i) p.w[i] = s.structure[i];
  switch (kind) {
    case RobotProperty::Misplaced:
      return s.misplaced;
    case RobotProperty::Blocked: {
      // verifier::violationsOf names the site and its two opposite blocks.
      for (const auto& v : verifier::violationsOf(design, masks, p.view(), true))
        if (v.kind == verifier::Property::Blocked) return v.cells;
      return {};
    }
    case RobotProperty::Trapped:
      return verifier::cellsOf(design, masks.unreachable(p).view());
    case RobotProperty::DeadEnd:
      return verifier::cellsOf(design, andNot(masks.all<verifier::kMaxWords>(), p).view());
  }
  return {};
}

// Appends and reads fields of a few bits each, little-endian, to and from bytes, a word at a

// The (robot, choice) steps on Swarm of a path of `stored` steps: from each concrete state, the
// first step whose result encodes as the stored path's next state does.
std::vector<std::pair<std::size_t, std::size_t>> concretePath(
    const Swarm& swarm, const StoredSwarm<true, true>& stored,
    const std::vector<std::pair<std::size_t, std::size_t>>& steps) {
  std::vector<std::uint8_t> bytes;
  stored.encode(swarm.initial(), bytes);
  Swarm::State canonical, concrete = swarm.initial();
  stored.decode(bytes, canonical);
  std::vector<std::pair<std::size_t, std::size_t>> path;
  std::vector<Swarm::Successor> out;
  std::vector<std::uint8_t> target, candidate;
  for (const auto& [robot, choice] : steps) {
    out.clear();
    swarm.successors(canonical, robot, out, false);
    if (choice >= out.size())
      throw std::logic_error("cairn internal error: a stored step of the robot-level search does not exist");
    target.clear();
    stored.encode(out[choice].state, target);
    stored.decode(target, canonical);
    std::optional<std::pair<std::size_t, std::size_t>> found;
    for (std::size_t r = 0; r < swarm.robots() && !found; ++r) {
      out.clear();
      swarm.successors(concrete, r, out, false);
      for (std::size_t c = 0; c < out.size() && !found; ++c) {
        candidate.clear();
        stored.encode(out[c].state, candidate);
        if (candidate == target) {
          found = {r, c};
          concrete = out[c].state;
        }
      }
    }
    if (!found)
      throw std::logic_error(
          "cairn internal error: the symmetry-reduced trace does not expand to a real one (are "
          "the robots interchangeable?)");
    path.push_back(*found);
  }
  return path;
}

}  // namespace detail

std::string_view toString(RobotProperty p) {
  static constexpr geometry::EnumNames<RobotProperty, kRobotProperties> kNames(
      {"dead_end", "blocked", "trapped", "misplaced"});
  return kNames[p];
}

std::string robotRulesName(const Swarm& swarm) { return "robots:" + swarm.protocol().rulesName(); }

RobotVerification refusedMemoryVerification(const Swarm& swarm, const InterleavingOptions& options,
                                            bool symmetry, bool withoutMemory, bool distributed) {
  const ProtocolMemory* memory = swarm.protocol().memory();
  const std::string obstacle =
      !symmetry ? std::string()
      : withoutMemory
          ? (memory ? memory->robotIdsMatterWithoutMemory(swarm.options()) : std::string())
          : robotSymmetryObstacle(swarm);
  RobotVerification v = detail::robotVerificationFrame(swarm, options, true, symmetry, obstacle);
  if (distributed) v.threads = 1;
  v.verdict = verifier::Verdict::Incomplete;
  v.limit = verifier::Limit::Memory;
  return v;
}

std::string robotSymmetryObstacle(const Swarm& swarm) {
  if (swarm.robots() > kMaxSymmetricRobots)
    return "robot symmetry is computed for at most " + std::to_string(kMaxSymmetricRobots) +
           " robots";
  const ProtocolSymmetry* symmetry = swarm.protocol().symmetry();
  if (!symmetry) return "the protocol does not say that robot ids play no part in it";
  return symmetry->robotIdsMatter(swarm.options());
}

namespace detail {

RobotVerification robotVerificationFrame(const Swarm& swarm, const InterleavingOptions& options,
                                         bool reduce, bool symmetryAsked,
                                         const std::string& obstacle) {
  RobotVerification v;
  v.rules = robotRulesName(swarm);
  v.robots = swarm.robots();
  v.algorithm = swarm.algorithmInfo().name;
  v.collisions = toString(swarm.options().collisions);
  v.protocol = swarm.protocolName();
  const bool symmetric = symmetryAsked && obstacle.empty();
  v.reduced = reduce || symmetric;
  v.threads = options.threads == 0 ? 1 : options.threads;
  if (symmetryAsked) {
    RobotSymmetry rs;
    rs.applied = symmetric;
    rs.reason = obstacle;
    v.symmetry = rs;
  }
  return v;
}

RobotCounterexample counterexampleOf(const Swarm& swarm, const DesignMasks& masks,
                                     const StoredSwarm<true, true>* symmetric,
                                     const ChosenState& chosen, bool livenessChecked) {
  RobotCounterexample cx;
  const SafetyMask m = chosen.safety;
  cx.kind = m & bitOf(RobotProperty::Misplaced) ? RobotProperty::Misplaced
            : m & bitOf(RobotProperty::Blocked) ? RobotProperty::Blocked
            : m & bitOf(RobotProperty::Trapped) ? RobotProperty::Trapped
                                                : RobotProperty::DeadEnd;
  cx.deadlock = chosen.terminal;
  cx.stuck = cx.kind == RobotProperty::DeadEnd &&
             (livenessChecked ? !chosen.canProgress : cx.deadlock);
  cx.path = chosen.storedSteps;
  // Under robot symmetry the steps number the robots of the stored (sorted) states: take, from
  // each concrete state, a step to a state stored as the next one on the path.
  if (symmetric) cx.path = concretePath(swarm, *symmetric, cx.path);
  cx.noReturnStep = chosen.noReturnStep;
  const auto taken = replaySteps(swarm, cx.path);
  cx.state = taken.empty() ? swarm.initial() : taken.back().state;
  std::size_t before = swarm.blocks(swarm.initial());
  std::vector<Cell> had = swarm.structure(swarm.initial());
  for (const auto& step : taken) {
    cx.steps.push_back(step.label);
    if (swarm.blocks(step.state) == before) continue;
    const std::vector<Cell> now = swarm.structure(step.state);
    std::vector<Cell> added;
    std::set_difference(now.begin(), now.end(), had.begin(), had.end(),
                        std::back_inserter(added), geometry::rowMajorLess);
    cx.trace.insert(cx.trace.end(), added.begin(), added.end());
    had = now;
    before = swarm.blocks(step.state);
  }
  cx.cells = explanationOf(swarm, masks, cx.state, cx.kind);
  cx.view = swarm.view(cx.state);
  return cx;
}

}  // namespace detail

RobotVerification verifyRobots(const Swarm& swarm, const InterleavingOptions& options,
                               bool reduce, bool symmetry) {
  using namespace detail;
  const DesignMasks masks(swarm.design());
  const auto level = [&swarm](const Swarm::State& s) {
    return static_cast<std::uint16_t>(swarm.blocks(s));
  };
  const std::string obstacle = symmetry ? robotSymmetryObstacle(swarm) : std::string();
  const bool symmetric = symmetry && obstacle.empty();
  std::optional<StoredSwarm<true, true>> symmetricMachine;
  InterleavingResult r;
  if (symmetric) {
    symmetricMachine.emplace(swarm);
    r = exploreInterleavings(*symmetricMachine, SafetyCheck{masks}, level, options);
  } else if (reduce) {
    r = exploreInterleavings(StoredSwarm<true, false>{swarm}, SafetyCheck{masks}, level, options);
  } else {
    r = exploreInterleavings(StoredSwarm<false, false>{swarm}, SafetyCheck{masks}, level, options);
  }
  const InterleavingGraph& g = r.graph;

  RobotVerification v = robotVerificationFrame(swarm, options, reduce, symmetry, obstacle);
  v.storedStateBytes = r.storedStateBytes;
  v.depth = r.depth;
  v.limit = r.limit;
  v.peakMemoryBytes = r.peakMemoryBytes;
  v.livenessChecked = r.finished();
  // Every count is of the states the stored ones stand for (their orbits under robot symmetry);
  // the stored ones are counted beside, in `symmetry`.
  RobotCounts all, stored;
  const auto orbitOf = [&](std::uint32_t s) -> std::uint64_t {
    return g.orbit.empty() ? 1 : g.orbit[s];
  };
  auto countTransitions = [&](std::uint32_t s) -> std::uint64_t {
    return s < g.expanded() ? g.edgeBegin[s + 1] - g.edgeBegin[s] : 0;
  };

  std::optional<std::uint32_t> firstUnsafe, firstDeadEnd, firstStuck;
  std::vector<bool> reach, progress;
  if (v.livenessChecked) {
    reach = canComplete(g);
    progress = canProgress(g);
  }
  for (std::uint32_t s = 0; s < g.size(); ++s) {
    const std::uint64_t w = orbitOf(s);
    auto add = [&](std::uint64_t RobotCounts::*field, std::uint64_t n) {
      all.*field += n * w;
      stored.*field += n;
    };
    add(&RobotCounts::states, 1);
    add(&RobotCounts::transitions, countTransitions(s));
    const SafetyMask m = g.safety(s);
    for (RobotProperty p :
         {RobotProperty::Blocked, RobotProperty::Trapped, RobotProperty::Misplaced})
      if (m & bitOf(p)) {
        all.violations[static_cast<std::size_t>(p)] += w;
        ++stored.violations[static_cast<std::size_t>(p)];
      }
    if (m != 0 && !firstUnsafe) firstUnsafe = s;
    add(&RobotCounts::completeStates, g.complete(s));
    const bool deadlock = g.terminal(s);  // expanded, no step, not complete
    add(&RobotCounts::deadlocks, deadlock);
    const bool deadEnd = v.livenessChecked ? !reach[s] : deadlock;
    if (deadEnd) {
      all.violations[static_cast<std::size_t>(RobotProperty::DeadEnd)] += w;
      ++stored.violations[static_cast<std::size_t>(RobotProperty::DeadEnd)];
      if (!firstDeadEnd) firstDeadEnd = s;
      const bool stuck = v.livenessChecked ? !progress[s] : deadlock;
      add(&RobotCounts::stuck, stuck);
      if (stuck && !firstStuck) firstStuck = s;
    }
  }
  static_cast<RobotCounts&>(v) = all;
  v.storedStates = stored.states;
  if (v.symmetry) v.symmetry->stored = stored;

  // The least id is the first state a sequential breadth-first search reaches: the shortest
  // trace, and among those the one of the least (robot, choice) steps from the first parents.
  const std::optional<std::uint32_t> chosen =
      firstUnsafe ? firstUnsafe : firstStuck ? firstStuck : firstDeadEnd;
  if (chosen) {
    ChosenState c;
    c.safety = g.safety(*chosen);
    c.terminal = g.terminal(*chosen);
    c.canProgress = !v.livenessChecked || progress[*chosen];
    c.storedSteps = g.stepsTo(*chosen);
    if (v.livenessChecked) {
      const std::vector<std::uint32_t> ids = g.statesTo(*chosen);
      for (std::size_t i = 0; i < ids.size(); ++i)
        if (!reach[ids[i]]) {
          c.noReturnStep = i;
          break;
        }
    }
    v.counterexample = counterexampleOf(swarm, masks, symmetric ? &*symmetricMachine : nullptr,
                                        c, v.livenessChecked);
  }
  v.verdict = robotVerdict(firstUnsafe.has_value(), v.deadlocks, v.livenessChecked,
                           firstDeadEnd.has_value());
  v.seconds = r.seconds;
  return v;
}

}  // namespace cairn::planner
