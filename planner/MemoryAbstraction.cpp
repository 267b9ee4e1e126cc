#include "planner/MemoryAbstraction.h"

#include <algorithm>
#include <atomic>
#include <stdexcept>

#include "planner/RobotAlgorithms.h"
#include "planner/RobotSearchParts.h"
#include "planner/protocols/RobotProtocol.h"
#include "verifier/DesignMasks.h"

namespace cairn::planner {

namespace {

// The answers fit the byte after the stored state: at most 7 questions (the robots asked).
constexpr std::size_t kMaxAbstractRobots = 7;

}  // namespace

std::string memoryAbstractionObstacle(const Swarm& swarm) {
  if (swarm.initial().labels.empty())
    return "algorithm " + swarm.algorithmInfo().name +
           " keeps no robot memory, so there is nothing to abstract (the exact search is the "
           "same)";
  if (swarm.robots() > kMaxAbstractRobots)
    return "the memory abstraction is computed for at most " +
           std::to_string(kMaxAbstractRobots) + " robots";
  return {};
}

namespace detail {

struct MemoryFreeSwarm::Impl {
  std::optional<StoredSwarm<true, true>> symmetric;
  std::optional<StoredSwarm<true, false>> plain;
};

MemoryFreeSwarm::MemoryFreeSwarm(const Swarm& swarm, bool symmetric)
    : swarm_(swarm), impl_(std::make_unique<Impl>()) {
  // A serial number, not the address, tells this machine's cached state (successors) from a
  // later machine's at the same address.
  static std::atomic<std::uint64_t> machines{0};
  serial_ = ++machines;
  if (!memoryAbstractionObstacle(swarm).empty())
    throw std::logic_error("memory abstraction: " + memoryAbstractionObstacle(swarm));
  if (symmetric)
    impl_->symmetric.emplace(swarm);
  else
    impl_->plain.emplace(swarm);
}

MemoryFreeSwarm::~MemoryFreeSwarm() = default;

Swarm::State MemoryFreeSwarm::forget(Swarm::State s) const {
  std::fill(s.labels.begin(), s.labels.end(), 0);
  return s;
}

Swarm::State MemoryFreeSwarm::summarize(const Swarm::State& before, std::size_t actor,
                                        Swarm::State after) const {
  swarm_.protocol().summarizeMemory(before, actor, after);
  return after;
}

MemoryFreeSwarm::State MemoryFreeSwarm::initial() const { return {forget(swarm_.initial()), 0}; }

std::size_t MemoryFreeSwarm::robots() const { return swarm_.robots(); }

bool MemoryFreeSwarm::complete(const State& s) const {
  return s.knowledge == 0 && swarm_.complete(s.swarm);
}

std::vector<std::size_t> MemoryFreeSwarm::questions(const Swarm::State& s) const {
  std::vector<std::size_t> asked;
  swarm_.protocol().memoryQuestions(s, asked);
  return asked;
}

void MemoryFreeSwarm::encode(const State& s, std::vector<std::uint8_t>& out) const {
  if (impl_->symmetric)
    impl_->symmetric->encode(s.swarm, out);
  else
    impl_->plain->encode(s.swarm, out);
  out.push_back(static_cast<std::uint8_t>(s.knowledge));
}

void MemoryFreeSwarm::decode(std::span<const std::uint8_t> bytes, State& s) const {
  const auto body = bytes.first(bytes.size() - 1);
  if (impl_->symmetric)
    impl_->symmetric->decode(body, s.swarm);
  else
    impl_->plain->decode(body, s.swarm);
  s.knowledge = bytes.back();
}

std::uint16_t MemoryFreeSwarm::orbit(std::span<const std::uint8_t> bytes) const {
  return impl_->symmetric ? impl_->symmetric->orbit(bytes.first(bytes.size() - 1)) : 1;
}

void MemoryFreeSwarm::successors(const State& s, std::size_t r, std::vector<Successor>& out,
                                 bool withLabels) const {
  // The robots as stored, so that the answers of a knowledge node name the robots its decoded
  // state has in the same places; and the concrete state of its answers. The search asks for
  // each robot's steps in turn: both are kept for the next robot's call.
  thread_local State given, canonical;
  thread_local std::vector<std::uint8_t> bytes;
  thread_local std::vector<std::size_t> asked;
  thread_local Swarm::State concrete;
  thread_local std::uint64_t owner = 0;
  if (owner != serial_ || s.knowledge != given.knowledge || !(s.swarm == given.swarm)) {
    owner = serial_;
    given = s;
    canonical = s;
    if (impl_->symmetric) {
      bytes.clear();
      encode(s, bytes);
      decode(bytes, canonical);
    }
    asked = questions(canonical.swarm);
    concrete = canonical.swarm;
    swarm_.protocol().assumeMemory(concrete, asked,
                                   canonical.knowledge == 0 ? 0 : canonical.knowledge - 1);
  }
  if (canonical.knowledge == 0 && !asked.empty()) {
    if (r != 0) return;
    for (std::uint32_t answers = 0; answers < (1u << asked.size()); ++answers) {
      Successor k{{canonical.swarm, answers + 1}, {}};
      if (withLabels) {
        k.label = "memory:";
        for (std::size_t i = 0; i < asked.size(); ++i)
          k.label += std::string(i == 0 ? " " : ", ") + "robot " + std::to_string(asked[i]) +
                     ((answers >> i & 1u) ? " knows" : " does not know") +
                     " the block on its left";
      }
      out.push_back(std::move(k));
    }
    return;
  }
  thread_local std::vector<Swarm::Successor> steps;
  steps.clear();
  swarm_.successors(concrete, r, steps, withLabels);
  for (Swarm::Successor& t : steps)
    out.push_back({{summarize(canonical.swarm, r, std::move(t.state)), 0}, std::move(t.label)});
}

}  // namespace detail

RobotVerification verifyRobotsWithoutMemory(const Swarm& swarm, const InterleavingOptions& options,
                                            bool symmetry) {
  using namespace detail;
  const DesignMasks masks(swarm.design());
  std::string obstacle;
  if (symmetry) {
    obstacle = swarm.robots() > kMaxSymmetricRobots
                   ? robotSymmetryObstacle(swarm)
                   : swarm.protocol().robotIdsMatterWithoutMemory(swarm.options());
  }
  const bool symmetric = symmetry && obstacle.empty();
  const MemoryFreeSwarm machine(swarm, symmetric);
  const SafetyCheck safety{masks};
  // Level 1 marks the knowledge nodes (the search's progress measure is not used here).
  const InterleavingResult r = exploreInterleavings(
      machine, [&](const MemoryFreeSwarm::State& s) { return safety(s.swarm); },
      [](const MemoryFreeSwarm::State& s) { return std::uint16_t{s.knowledge != 0}; }, options);
  const InterleavingGraph& g = r.graph;

  RobotVerification v = robotVerificationFrame(swarm, options, true, symmetry, obstacle);
  v.storedStateBytes = r.storedStateBytes;
  v.storedStates = g.size();
  v.depth = r.depth;
  v.limit = r.limit;
  v.peakMemoryBytes = r.peakMemoryBytes;
  v.seconds = r.seconds;
  v.livenessChecked = r.finished();

  const auto knowledgeNode = [&](std::uint32_t s) { return g.level[s] != 0; };
  std::vector<bool> universal(g.size(), false);
  for (std::uint32_t s = 0; s < g.expanded(); ++s)
    universal[s] = !knowledgeNode(s) && g.edgeBegin[s + 1] > g.edgeBegin[s] &&
                   knowledgeNode(g.edges[g.edgeBegin[s]]);
  std::vector<bool> win;
  if (v.livenessChecked) win = canForceComplete(g, universal);

  RobotMemoryAbstraction a;
  RobotCounts stored;
  for (std::uint32_t s = 0; s < g.size(); ++s) {
    const std::uint64_t w = g.orbit.empty() ? 1 : g.orbit[s];
    const std::uint64_t steps =
        s < g.expanded() && !universal[s] ? g.edgeBegin[s + 1] - g.edgeBegin[s] : 0;
    v.transitions += steps * w;
    stored.transitions += steps;
    if (knowledgeNode(s)) {
      ++a.knowledgeNodes;
      continue;
    }
    v.states += w;
    ++stored.states;
    v.completeStates += g.complete(s) * w;
    stored.completeStates += g.complete(s);
    if (g.safety(s) != 0) a.unsafeStates += w;
    if (v.livenessChecked && !win[s]) a.undecidedStates += w;
  }
  if (v.symmetry) v.symmetry->stored = stored;
  v.abstraction = a;
  if (!v.livenessChecked)
    v.verdict = verifier::Verdict::Incomplete;
  else if (a.unsafeStates != 0 || a.undecidedStates != 0) {
    v.verdict = verifier::Verdict::Incomplete;
    v.limit = verifier::Limit::Engine;
  } else {
    v.verdict = verifier::Verdict::Correct;
  }
  return v;
}

}  // namespace cairn::planner
