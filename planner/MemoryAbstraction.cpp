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

// A node's knowledge is stored after the state: answers + 1, or a flag and a picked robot. One
// byte holds the answers to 6 questions (1B asks at most two a robot, so 3 robots), two bytes
// those to 14.
constexpr std::size_t kMaxAbstractRobots = 6;
static_assert(kMaxAbstractRobots <= kMaxSymmetricRobots);

}  // namespace

std::string memoryAbstractionObstacle(const Swarm& swarm) {
  if (swarm.initial().labels.empty())
    return "algorithm " + swarm.algorithmInfo().name +
           " keeps no robot memory, so there is nothing to abstract (the exact search is the "
           "same)";
  if (swarm.robots() > kMaxAbstractRobots)
    return "the memory abstraction is computed for at most " + std::to_string(kMaxAbstractRobots) +
           " robots";
  return {};
}

namespace detail {

struct MemoryFreeSwarm::Impl {
  std::optional<StoredSwarm<true, true>> symmetric;
  std::optional<StoredSwarm<true, false>> plain;
};

MemoryFreeSwarm::MemoryFreeSwarm(const Swarm& swarm, bool symmetric, bool decomposed)
    : swarm_(swarm), impl_(std::make_unique<Impl>()), decomposed_(decomposed) {
  // A serial number, not the address, tells this machine's cached state (successors) from a
  // later machine's at the same address.
  static std::atomic<std::uint64_t> machines{0};
  serial_ = ++machines;
  if (!memoryAbstractionObstacle(swarm).empty())
    throw std::logic_error("memory abstraction: " + memoryAbstractionObstacle(swarm));
  if (swarm.robots() > 3) knowledgeBytes_ = 2;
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

std::vector<MemoryQuestion> MemoryFreeSwarm::questions(const Swarm::State& s) const {
  std::vector<MemoryQuestion> asked;
  swarm_.protocol().memoryQuestions(s, asked);
  return asked;
}

void MemoryFreeSwarm::encode(const State& s, std::vector<std::uint8_t>& out) const {
  if (impl_->symmetric)
    impl_->symmetric->encode(s.swarm, out);
  else
    impl_->plain->encode(s.swarm, out);
  const std::uint32_t v =
      s.knowledge < kPicked ? s.knowledge : pickedFlag() | (s.knowledge - kPicked);
  for (unsigned i = 0; i < knowledgeBytes_; ++i)
    out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void MemoryFreeSwarm::decode(std::span<const std::uint8_t> bytes, State& s) const {
  const auto body = bytes.first(bytes.size() - knowledgeBytes_);
  if (impl_->symmetric)
    impl_->symmetric->decode(body, s.swarm);
  else
    impl_->plain->decode(body, s.swarm);
  std::uint32_t v = 0;
  for (unsigned i = 0; i < knowledgeBytes_; ++i)
    v |= std::uint32_t{bytes[body.size() + i]} << (8 * i);
  s.knowledge = v & pickedFlag() ? kPicked + (v & ~pickedFlag()) : v;
  s.decoded = true;
}

std::uint16_t MemoryFreeSwarm::orbit(std::span<const std::uint8_t> bytes) const {
  return impl_->symmetric ? impl_->symmetric->orbit(bytes.first(bytes.size() - knowledgeBytes_))
                          : 1;
}

std::string MemoryFreeSwarm::answersText(const std::vector<MemoryQuestion>& asked,
                                         const std::vector<std::size_t>& which,
                                         std::uint32_t answers) {
  std::string text = "memory:";
  for (std::size_t i : which)
    text += std::string(text.size() == 7 ? " " : ", ") + "robot " + std::to_string(asked[i].robot) +
            " " + ((answers >> i & 1u) ? asked[i].yes : asked[i].no);
  return text;
}

void MemoryFreeSwarm::successors(const State& s, std::size_t r, std::vector<Successor>& out,
                                 bool withLabels) const {
  // The robots as stored, so that the answers of a node name the robots its decoded state has
  // in the same places; its questions, and which of them each robot's step reads. The search
  // asks for each robot's steps in turn: these are kept for the next robot's call.
  thread_local State given, canonical;
  thread_local std::vector<std::uint8_t> bytes;
  thread_local std::vector<MemoryQuestion> asked;
  thread_local std::vector<std::vector<std::size_t>> reads;  // per robot, indices into asked
  thread_local bool split = false;
  thread_local std::uint64_t owner = 0;
  if (owner != serial_ || s.knowledge != given.knowledge || !(s.swarm == given.swarm)) {
    owner = serial_;
    given = s;
    canonical = s;
    if (impl_->symmetric && !s.decoded) {
      bytes.clear();
      encode(s, bytes);
      decode(bytes, canonical);
    }
    asked = questions(canonical.swarm);
    reads = readsOf(canonical.swarm, asked);
    split = decomposed_;
    std::vector<bool> taken(asked.size(), false);
    for (const auto& q : reads)
      for (std::size_t i : q) {
        split = split && !taken[i];
        taken[i] = true;
      }
  }
  thread_local Swarm::State concrete;
  thread_local std::vector<Swarm::Successor> steps;
  // Robot p's steps from the concrete state of `answers`; with `self` for none (p cannot act).
  const auto stepsOf = [&](std::size_t p, std::uint32_t answers, const State* self) {
    concrete = canonical.swarm;
    swarm_.protocol().assumeMemory(concrete, asked, answers);
    steps.clear();
    swarm_.successors(concrete, p, steps, withLabels);
    if (steps.empty() && self) out.push_back({*self, withLabels ? "cannot act" : ""});
    for (Swarm::Successor& t : steps)
      out.push_back({{summarize(canonical.swarm, p, std::move(t.state)), 0}, std::move(t.label)});
  };

  const std::uint32_t k = canonical.knowledge;
  if (k >= kPicked) {
    // Robot p picked: the adversary answers the questions its step reads; every answer must let
    // it act (an answer that does not is a successor that is never won: this node itself).
    if (r != 0) return;
    const std::size_t p = k - kPicked;
    const std::vector<std::size_t>& q = reads[p];
    for (std::uint32_t combo = 0; combo < (1u << q.size()); ++combo) {
      std::uint32_t answers = 0;
      for (std::size_t j = 0; j < q.size(); ++j)
        if (combo >> j & 1u) answers |= 1u << q[j];
      const std::size_t before = out.size();
      stepsOf(p, answers, &canonical);
      if (out.size() - before > 1)
        throw std::logic_error("memory abstraction: a robot whose step reads memory has a choice");
    }
    return;
  }
  if (k != 0) {  // a knowledge node: every robot's steps under its answers
    stepsOf(r, k - 1, nullptr);
    return;
  }
  if (asked.empty() || (split && reads[r].empty())) {
    stepsOf(r, 0, nullptr);
    return;
  }
  if (split) {
    // The robots' steps read disjoint questions: "for every answer, some robot's step wins" is
    // "some robot's step wins for every answer to its own questions", so the scheduler picks
    // the robot first.
    Successor picked{{canonical.swarm, kPicked + static_cast<std::uint32_t>(r)}, {}};
    if (withLabels)
      picked.label = "robot " + std::to_string(r) + " picked, " +
                     answersText(asked, reads[r], ~0u) + " or not";
    out.push_back(std::move(picked));
    return;
  }
  // Questions shared between robots' steps: the adversary answers them all first.
  if (r != 0) return;
  if (asked.size() > maxQuestions())
    throw std::logic_error("memory abstraction: " + std::to_string(asked.size()) +
                           " questions, more than a node's answers hold");
  std::vector<std::size_t> all(asked.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  for (std::uint32_t answers = 0; answers < (1u << asked.size()); ++answers) {
    out.push_back({{canonical.swarm, answers + 1},
                   withLabels ? answersText(asked, all, answers) : std::string()});
  }
}

std::vector<std::vector<std::size_t>> MemoryFreeSwarm::readsOf(
    const Swarm::State& s, const std::vector<MemoryQuestion>& asked) const {
  // A robot's own questions (its locating step), and those of the questioned robots on its site
  // that attaching there reads (whether they want it too: RobotStep::mayAttach).
  std::vector<std::vector<std::size_t>> reads(s.robots.size());
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    const RobotState& o = s.robots[r];
    for (std::size_t i = 0; i < asked.size(); ++i) {
      const RobotState& q = s.robots[asked[i].robot];
      if (asked[i].robot == r ||
          (asked[i].readOnSite && o.atStructure() && q.x == o.x && q.y == o.y))
        reads[r].push_back(i);
    }
  }
  return reads;
}

}  // namespace detail

RobotVerification verifyRobotsWithoutMemory(const Swarm& swarm, const InterleavingOptions& options,
                                            bool symmetry, bool decomposed) {
  using namespace detail;
  const DesignMasks masks(swarm.design());
  // At most kMaxAbstractRobots robots, fewer than symmetry's own bound.
  const std::string obstacle =
      symmetry ? swarm.protocol().robotIdsMatterWithoutMemory(swarm.options()) : std::string();
  const bool symmetric = symmetry && obstacle.empty();
  const MemoryFreeSwarm machine(swarm, symmetric, decomposed);
  const SafetyCheck safety{masks};
  // The level tells the nodes apart (the search's progress measure is not used here): 0 an
  // abstract state, 1 a knowledge node, 2 a picked robot's node.
  const InterleavingResult r = exploreInterleavings(
      machine, [&](const MemoryFreeSwarm::State& s) { return safety(s.swarm); },
      [](const MemoryFreeSwarm::State& s) {
        return static_cast<std::uint16_t>(s.knowledge == 0 ? 0 : s.knowledge < kPicked ? 1 : 2);
      },
      options);
  const InterleavingGraph& g = r.graph;

  RobotVerification v = robotVerificationFrame(swarm, options, true, symmetry, obstacle);
  v.storedStateBytes = r.storedStateBytes;
  v.storedStates = g.size();
  v.depth = r.depth;
  v.limit = r.limit;
  v.peakMemoryBytes = r.peakMemoryBytes;
  v.seconds = r.seconds;
  v.livenessChecked = r.finished();

  // The adversary's nodes: picked robots' nodes, and abstract states whose successors are
  // knowledge nodes.
  const auto gameNode = [&](std::uint32_t s) { return g.level[s] != 0; };
  std::vector<bool> universal(g.size(), false);
  for (std::uint32_t s = 0; s < g.expanded(); ++s)
    universal[s] = g.level[s] == 2 || (g.level[s] == 0 && g.edgeBegin[s + 1] > g.edgeBegin[s] &&
                                       g.level[g.edges[g.edgeBegin[s]]] == 1);
  std::vector<bool> win;
  if (v.livenessChecked) win = canForceComplete(g, universal);

  RobotMemoryAbstraction a;
  RobotCounts stored;
  for (std::uint32_t s = 0; s < g.size(); ++s) {
    const std::uint64_t w = g.orbit.empty() ? 1 : g.orbit[s];
    const std::uint64_t edges = s < g.expanded() ? g.edgeBegin[s + 1] - g.edgeBegin[s] : 0;
    v.transitions += edges * w;
    stored.transitions += edges;
    if (gameNode(s)) {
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
