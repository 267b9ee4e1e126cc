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

// 1B asks at most two questions a robot, and a node's answers hold kMaxGroupQuestions.
constexpr std::size_t kMaxAbstractRobots = 6;
static_assert(2 * kMaxAbstractRobots <= detail::MemoryFreeSwarm::kMaxGroupQuestions);
static_assert(kMaxAbstractRobots < (1u << (16 - detail::MemoryFreeSwarm::kGroupShift)));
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
  for (unsigned i = 0; i < knowledgeBytes_; ++i)
    out.push_back(static_cast<std::uint8_t>(s.knowledge >> (8 * i)));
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
  s.knowledge = v;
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
  // The robots whose steps share questions, as groups: per robot the lowest robot of its group
  // (all robots in one group when the game is not decomposed), and per group its questions.
  thread_local std::vector<std::size_t> groupOf;
  thread_local std::vector<std::vector<std::size_t>> groupQuestions;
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
    groupQuestions.assign(reads.size(), {});
    groupOf.assign(reads.size(), 0);
    if (decomposed_) groupOf = groupsOf(reads, asked.size());
    for (std::size_t p = 0; p < reads.size(); ++p) {
      std::vector<std::size_t>& q = groupQuestions[groupOf[p]];
      q.insert(q.end(), reads[p].begin(), reads[p].end());
    }
    for (std::vector<std::size_t>& q : groupQuestions) {
      std::sort(q.begin(), q.end());
      q.erase(std::unique(q.begin(), q.end()), q.end());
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
  // The answers of combination `combo` of the questions q, as bits of `asked`.
  const auto answersOf = [](const std::vector<std::size_t>& q, std::uint32_t combo) {
    std::uint32_t answers = 0;
    for (std::size_t j = 0; j < q.size(); ++j)
      if (combo >> j & 1u) answers |= 1u << q[j];
    return answers;
  };

  const std::uint32_t k = canonical.knowledge;
  const std::size_t group = groupOf[r];
  if (k != 0) {  // a knowledge node: the steps of its group's robots under its answers
    const std::uint32_t tag = k >> kGroupShift;  // 0: every robot's
    if (tag == 0 || group + 1 == tag) stepsOf(r, (k & kAnswersMask) - 1, nullptr);
    return;
  }
  const std::vector<std::size_t>& q = groupQuestions[group];
  if (q.empty()) {
    stepsOf(r, 0, nullptr);
    return;
  }
  // The adversary answers the questions of r's group, then the scheduler picks a step of one
  // of its robots. Groups read disjoint questions, and "for every answer, some robot's step
  // wins" is "in some group, for every answer to its questions, some robot's step wins", so
  // the scheduler picks the group first: its successors are one choice of the scheduler's,
  // joined, among which the adversary picks.
  if (decomposed_ && std::count(groupOf.begin(), groupOf.end(), group) == 1) {
    // A group of one robot: its steps, one per answer (this state itself where an answer does
    // not let it act: a successor never won through this choice).
    for (std::uint32_t combo = 0; combo < (1u << q.size()); ++combo) {
      const std::uint32_t answers = answersOf(q, combo);
      const std::size_t before = out.size();
      stepsOf(r, answers, &canonical);
      if (out.size() - before != 1)
        throw std::logic_error("memory abstraction: a robot whose step reads memory has a choice");
      out.back().joined = combo != 0;
      if (withLabels) out.back().label = answersText(asked, q, answers) + "; " + out.back().label;
    }
    return;
  }
  // Robots sharing questions: the group's lowest robot gives a knowledge node per answer.
  if (r != group) return;
  if (q.size() > kMaxGroupQuestions)
    throw std::logic_error("memory abstraction: " + std::to_string(q.size()) +
                           " questions, more than a node's answers hold");
  const std::uint32_t tag = decomposed_ ? static_cast<std::uint32_t>(group + 1) << kGroupShift : 0;
  for (std::uint32_t combo = 0; combo < (1u << q.size()); ++combo) {
    const std::uint32_t answers = answersOf(q, combo);
    out.push_back({{canonical.swarm, tag | (answers + 1)},
                   withLabels ? answersText(asked, q, answers) : std::string(),
                   combo != 0});
  }
}

std::vector<std::size_t> MemoryFreeSwarm::groupsOf(
    const std::vector<std::vector<std::size_t>>& reads, std::size_t questions) {
  // Union of the robots that read a question, each group named by its lowest robot.
  std::vector<std::size_t> group(reads.size());
  for (std::size_t p = 0; p < group.size(); ++p) group[p] = p;
  const auto find = [&](std::size_t p) {
    while (group[p] != p) p = group[p] = group[group[p]];
    return p;
  };
  std::vector<std::size_t> reader(questions, reads.size());
  for (std::size_t p = 0; p < reads.size(); ++p)
    for (std::size_t i : reads[p]) {
      if (reader[i] == reads.size()) {
        reader[i] = p;
        continue;
      }
      const std::size_t a = find(reader[i]), b = find(p);
      if (a != b) group[std::max(a, b)] = std::min(a, b);
    }
  for (std::size_t p = 0; p < group.size(); ++p) group[p] = find(p);
  return group;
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
  // abstract state, 1 a knowledge node.
  const InterleavingResult r = exploreInterleavings(
      machine, [&](const MemoryFreeSwarm::State& s) { return safety(s.swarm); },
      [](const MemoryFreeSwarm::State& s) {
        return static_cast<std::uint16_t>(s.knowledge == 0 ? 0 : 1);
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

  // The adversary's choices are the joined runs of edges (knowledge nodes, or a robot's steps
  // under each answer): no node is the adversary's alone.
  const auto gameNode = [&](std::uint32_t s) { return g.level[s] != 0; };
  const std::vector<bool> universal(g.size(), false);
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
