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

// 1B asks at most two questions a robot, and a group's answers cover kMaxGroupQuestions.
constexpr std::size_t kMaxAbstractRobots = 6;
static_assert(2 * kMaxAbstractRobots <= detail::MemoryFreeSwarm::kMaxGroupQuestions);
static_assert(kMaxAbstractRobots <= kMaxSymmetricRobots);

}  // namespace

std::string memoryAbstractionObstacle(const Swarm& swarm) {
  if (swarm.initial().robotMemory.empty())
    return "algorithm " + swarm.algorithmInfo().name +
           " keeps no robot memory, so there is nothing to abstract (the exact search is the "
           "same)";
  if (!swarm.protocol().memory())
    return "algorithm " + swarm.algorithmInfo().name +
           "'s protocol gives no abstraction of its robots' memory";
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
  std::fill(s.robotMemory.begin(), s.robotMemory.end(), 0);
  return s;
}

Swarm::State MemoryFreeSwarm::summarize(const Swarm::State& before, std::size_t actor,
                                        Swarm::State after) const {
  swarm_.protocol().memory()->summarizeMemory(before, actor, after);
  return after;
}

MemoryFreeSwarm::State MemoryFreeSwarm::initial() const { return {forget(swarm_.initial())}; }

std::size_t MemoryFreeSwarm::robots() const { return swarm_.robots(); }

bool MemoryFreeSwarm::complete(const State& s) const { return swarm_.complete(s.swarm); }

std::vector<MemoryQuestion> MemoryFreeSwarm::questions(const Swarm::State& s) const {
  std::vector<MemoryQuestion> asked;
  swarm_.protocol().memory()->memoryQuestions(s, asked);
  return asked;
}

void MemoryFreeSwarm::encode(const State& s, std::vector<std::uint8_t>& out) const {
  if (impl_->symmetric)
    impl_->symmetric->encode(s.swarm, out);
  else
    impl_->plain->encode(s.swarm, out);
}

void MemoryFreeSwarm::decode(std::span<const std::uint8_t> bytes, State& s) const {
  if (impl_->symmetric)
    impl_->symmetric->decode(bytes, s.swarm);
  else
    impl_->plain->decode(bytes, s.swarm);
  s.decoded = true;
}

std::uint16_t MemoryFreeSwarm::orbit(std::span<const std::uint8_t> bytes) const {
  return impl_->symmetric ? impl_->symmetric->orbit(bytes) : 1;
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

namespace {

// What successors() and stepsUnder() know of the state they were last asked about, per thread:
// the search asks for each robot's steps in turn.
struct Given {
  std::uint64_t owner = 0;  // the machine's serial number
  MemoryFreeSwarm::State given, canonical;
  std::vector<std::uint8_t> bytes;
  std::vector<MemoryQuestion> asked;
  // Per robot the lowest robot of its group, per group its questions (indices into asked).
  std::vector<std::size_t> groupOf;
  std::vector<std::vector<std::size_t>> groupQuestions;
  Swarm::State concrete;
  std::vector<Swarm::Successor> steps;
};
thread_local Given cache;

}  // namespace

void MemoryFreeSwarm::prepare(const State& s) const {
  // The robots as stored, so that the answers name the robots its decoded state has in the
  // same places.
  Given& c = cache;
  if (c.owner == serial_ && s.swarm == c.given.swarm) return;
  c.owner = serial_;
  c.given = s;
  c.canonical = s;
  if (impl_->symmetric && !s.decoded) {
    c.bytes.clear();
    encode(s, c.bytes);
    decode(c.bytes, c.canonical);
  }
  c.asked = questions(c.canonical.swarm);
  const std::vector<std::vector<std::size_t>> reads = readsOf(c.canonical.swarm, c.asked);
  c.groupOf.assign(reads.size(), 0);
  if (decomposed_) c.groupOf = groupsOf(reads, c.asked.size());
  c.groupQuestions.assign(reads.size(), {});
  for (std::size_t p = 0; p < reads.size(); ++p) {
    std::vector<std::size_t>& q = c.groupQuestions[c.groupOf[p]];
    q.insert(q.end(), reads[p].begin(), reads[p].end());
  }
  for (std::vector<std::size_t>& q : c.groupQuestions) {
    std::sort(q.begin(), q.end());
    q.erase(std::unique(q.begin(), q.end()), q.end());
  }
}

void MemoryFreeSwarm::stepsOf(std::size_t r, std::uint32_t answers, std::vector<Successor>& out,
                              bool withLabels) const {
  Given& c = cache;
  c.concrete = c.canonical.swarm;
  swarm_.protocol().memory()->assumeMemory(c.concrete, c.asked, answers);
  c.steps.clear();
  swarm_.successors(c.concrete, r, c.steps, withLabels);
  for (Swarm::Successor& t : c.steps)
    out.push_back({{summarize(c.canonical.swarm, r, std::move(t.state))}, std::move(t.label)});
}

void MemoryFreeSwarm::stepsUnder(const State& s, std::uint32_t answers, std::size_t r,
                                 std::vector<Successor>& out) const {
  prepare(s);
  stepsOf(r, answers, out, true);
}

void MemoryFreeSwarm::successors(const State& s, std::size_t r, std::vector<Successor>& out,
                                 bool withLabels) const {
  prepare(s);
  const Given& c = cache;
  const std::size_t group = c.groupOf[r];
  const std::vector<std::size_t>& q = c.groupQuestions[group];
  if (q.empty()) {
    stepsOf(r, 0, out, withLabels);
    return;
  }
  // The adversary answers the questions of r's group, then the scheduler picks a step of one
  // of its robots. Groups read disjoint questions, and "for every answer, some robot's step
  // wins" is "in some group, for every answer to its questions, some robot's step wins", so
  // the scheduler picks the group first: the group's lowest robot gives the whole choice.
  if (r != group) return;
  if (q.size() > kMaxGroupQuestions)
    throw std::logic_error("memory abstraction: " + std::to_string(q.size()) +
                           " questions, more than a group's answers cover");
  if (std::count(c.groupOf.begin(), c.groupOf.end(), group) > 1)
    sharedAnswers_.fetch_add(1u << q.size(), std::memory_order_relaxed);
  for (std::uint32_t combo = 0; combo < (1u << q.size()); ++combo) {
    std::uint32_t answers = 0;
    for (std::size_t j = 0; j < q.size(); ++j)
      if (combo >> j & 1u) answers |= 1u << q[j];
    const std::size_t first = out.size();
    for (std::size_t p = 0; p < c.groupOf.size(); ++p)
      if (c.groupOf[p] == group) stepsOf(p, answers, out, withLabels);
    if (out.size() == first) out.push_back({c.canonical, withLabels ? "cannot act" : ""});
    for (std::size_t i = first; i < out.size(); ++i) {
      out[i].joined = i == first && combo != 0;
      out[i].orElse = i != first;
      if (withLabels) out[i].label = answersText(c.asked, q, answers) + "; " + out[i].label;
    }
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
  const ProtocolMemory* memory = swarm.protocol().memory();  // none: the machine refuses below
  const std::string obstacle =
      symmetry && memory ? memory->robotIdsMatterWithoutMemory(swarm.options()) : std::string();
  const bool symmetric = symmetry && obstacle.empty();
  const MemoryFreeSwarm machine(swarm, symmetric, decomposed);
  const SafetyCheck safety{masks};
  const InterleavingResult r = exploreInterleavings(
      machine, [&](const MemoryFreeSwarm::State& s) { return safety(s.swarm); }, options);
  const InterleavingGraph& g = r.graph;

  RobotVerification v = robotVerificationFrame(swarm, options, true, symmetry, obstacle);
  v.storedStateBytes = r.storedStateBytes;
  v.storedStates = g.size();
  v.depth = r.depth;
  v.limit = r.limit;
  v.peakMemoryBytes = r.peakMemoryBytes;
  v.seconds = r.seconds;
  v.livenessChecked = r.finished();

  std::vector<bool> win;
  if (v.livenessChecked) win = canForceComplete(g);

  RobotMemoryAbstraction a;
  a.sharedAnswers = machine.sharedAnswers();
  RobotCounts stored;
  for (std::uint32_t s = 0; s < g.size(); ++s) {
    const std::uint64_t w = g.orbit.empty() ? 1 : g.orbit[s];
    const std::uint64_t edges = s < g.expanded() ? g.edgeBegin[s + 1] - g.edgeBegin[s] : 0;
    v.transitions += edges * w;
    stored.transitions += edges;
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
