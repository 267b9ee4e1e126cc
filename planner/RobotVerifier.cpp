#include "planner/RobotVerifier.h"

#include <algorithm>
#include <iterator>

#include "geometry/EnumNames.h"
#include "planner/RobotAlgorithms.h"
#include "planner/protocols/RobotProtocol.h"
#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"

namespace cairn::planner {

using geometry::Cell;
using verifier::CellBits;
using verifier::DesignMasks;

namespace {

constexpr SafetyMask bitOf(RobotProperty p) {
  return static_cast<SafetyMask>(1u << static_cast<int>(p));
}

// The safety properties of one state, on its structure: misplaced blocks, and the verifier's
// blocked and trapped masks (the same functions the structure-level verifier uses).
struct SafetyCheck {
  const DesignMasks& masks;

  template <std::size_t K>
  SafetyMask check(const Swarm::State& s) const {
    CellBits<K> p;
    for (std::size_t i = 0; i < s.structure.size() && i < K; ++i) p.w[i] = s.structure[i];
    SafetyMask m = 0;
    if (!s.misplaced.empty()) m |= bitOf(RobotProperty::Misplaced);
    if (masks.blockedSites(p).any()) m |= bitOf(RobotProperty::Blocked);
    if (masks.unreachable(p).any()) m |= bitOf(RobotProperty::Trapped);
    return m;
  }
  SafetyMask operator()(const Swarm::State& s) const {
    return masks.words() == 1 ? check<1>(s) : check<verifier::kMaxWords>(s);
  }
};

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

// Swarm with a coarser encoding: Swarm::canonicalize zeroes the fields a robot's future never
// reads (the core's and each protocol's own), so states that differ only there are one state (the
// quotient is a bisimulation: same successors, in the same order, and the same properties).
// Traces are still replayed on Swarm itself, so counterexamples show the concrete states. Tests
// compare the verdicts with and without this reduction.
struct CanonicalSwarm {
  using State = Swarm::State;
  using Successor = Swarm::Successor;
  const Swarm& swarm;

  State initial() const { return swarm.initial(); }
  std::size_t robots() const { return swarm.robots(); }
  bool complete(const State& s) const { return swarm.complete(s); }
  void successors(const State& s, std::size_t r, std::vector<Successor>& out,
                  bool withLabels = true) const {
    swarm.successors(s, r, out, withLabels);
  }
  void encode(const State& s, std::vector<std::uint8_t>& out) const {
    State c = s;
    swarm.canonicalize(c);
    swarm.encode(c, out);
  }
};

}  // namespace

std::string_view toString(RobotProperty p) {
  static constexpr geometry::EnumNames<RobotProperty, kRobotProperties> kNames(
      {"dead_end", "blocked", "trapped", "misplaced"});
  return kNames[p];
}

std::string robotRulesName(const Swarm& swarm) { return "robots:" + swarm.protocol().rulesName(); }

RobotVerification verifyRobots(const Swarm& swarm, const InterleavingOptions& options,
                               bool reduce) {
  const DesignMasks masks(swarm.design());
  const auto level = [&swarm](const Swarm::State& s) {
    return static_cast<std::uint16_t>(swarm.blocks(s));
  };
  const InterleavingResult r =
      reduce ? exploreInterleavings(CanonicalSwarm{swarm},
                                    SafetyCheck{masks}, level, options)
             : exploreInterleavings(swarm, SafetyCheck{masks}, level, options);
  const InterleavingGraph& g = r.graph;

  RobotVerification v;
  v.rules = robotRulesName(swarm);
  v.robots = swarm.robots();
  v.algorithm = swarm.algorithmInfo().name;
  v.collisions = toString(swarm.options().collisions);
  v.protocol = swarm.protocolName();
  v.reduced = reduce;
  v.states = g.size();
  v.transitions = r.transitions;
  v.depth = r.depth;
  v.limit = r.limit;
  v.peakMemoryBytes = r.peakMemoryBytes;
  v.livenessChecked = r.finished();

  std::optional<std::uint32_t> firstUnsafe, firstDeadEnd, firstStuck;
  std::vector<bool> reach, progress;
  if (v.livenessChecked) {
    reach = canComplete(g);
    progress = canProgress(g);
  }
  for (std::uint32_t s = 0; s < g.size(); ++s) {
    const SafetyMask m = g.safety(s);
    for (RobotProperty p :
         {RobotProperty::Blocked, RobotProperty::Trapped, RobotProperty::Misplaced})
      if (m & bitOf(p)) ++v.violations[static_cast<std::size_t>(p)];
    if (m != 0 && !firstUnsafe) firstUnsafe = s;
    v.completeStates += g.complete(s);
    const bool deadlock = g.terminal(s);  // expanded, no step, not complete
    v.deadlocks += deadlock;
    const bool deadEnd = v.livenessChecked ? !reach[s] : deadlock;
    if (deadEnd) {
      ++v.violations[static_cast<std::size_t>(RobotProperty::DeadEnd)];
      if (!firstDeadEnd) firstDeadEnd = s;
      const bool stuck = v.livenessChecked ? !progress[s] : deadlock;
      v.stuck += stuck;
      if (stuck && !firstStuck) firstStuck = s;
    }
  }

  const std::optional<std::uint32_t> chosen =
      firstUnsafe ? firstUnsafe : firstStuck ? firstStuck : firstDeadEnd;
  if (chosen) {
    RobotCounterexample cx;
    const SafetyMask m = g.safety(*chosen);
    cx.kind = m & bitOf(RobotProperty::Misplaced) ? RobotProperty::Misplaced
              : m & bitOf(RobotProperty::Blocked) ? RobotProperty::Blocked
              : m & bitOf(RobotProperty::Trapped) ? RobotProperty::Trapped
                                                  : RobotProperty::DeadEnd;
    cx.deadlock = g.terminal(*chosen);
    cx.stuck = cx.kind == RobotProperty::DeadEnd &&
               (v.livenessChecked ? !progress[*chosen] : cx.deadlock);
    cx.path = g.stepsTo(*chosen);
    if (v.livenessChecked) {
      std::vector<std::uint32_t> ids;  // the states along the trace, the initial one first
      for (std::uint32_t s = *chosen; s != 0; s = g.parent[s]) ids.push_back(s);
      ids.push_back(0);
      std::reverse(ids.begin(), ids.end());
      for (std::size_t i = 0; i < ids.size(); ++i)
        if (!reach[ids[i]]) {
          cx.noReturnStep = i;
          break;
        }
    }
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
    v.counterexample = std::move(cx);
  }
  // A safety violation or a deadlock is a counterexample whatever lies beyond a limit; anything
  // else found on a partial graph is not an answer.
  if (firstUnsafe || v.deadlocks != 0 || (v.livenessChecked && firstDeadEnd))
    v.verdict = verifier::Verdict::Counterexample;
  else
    v.verdict = v.livenessChecked ? verifier::Verdict::Correct : verifier::Verdict::Incomplete;
  v.seconds = r.seconds;
  return v;
}

}  // namespace cairn::planner
