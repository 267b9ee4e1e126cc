#include "planner/ConstructionOrder.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>

#include "geometry/EnumNames.h"
#include "planner/ScheduleModel.h"
#include "planner/ScheduleProblem.h"
#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"
#include "verifier/Interrupt.h"
#include "verifier/search/HashSet.h"

namespace cairn::planner {

using geometry::Cell;
using verifier::CellBits;
using verifier::kMaxWords;
using verifier::Word;

std::string toString(ScheduleMethod m) { return m == ScheduleMethod::Exact ? "exact" : "greedy"; }

std::string_view toString(ScheduleStrategy s) {
  static constexpr geometry::EnumNames<ScheduleStrategy, 4> kNames(
      {"greedy", "exact", "drop-aware-search", "one-robot-compaction"});
  return kNames[s];
}

namespace {

using namespace schedule;

// The nodes a schedule search has met, each by its bytes: P's `words` words, then its protocol
// states (sorted, each of the rule set's protocolBytes), so equal nodes <=> equal bytes. The set
// is not charged to a memory budget: the drop-aware search's budget of rounds bounds it.
class NodeSet {
 public:
  explicit NodeSet(std::size_t words) : words_(words) {}
  // Whether `n` was new.
  bool insert(const Node& n) { return set_.insert(bytesOf(n)).second; }
  bool contains(const Node& n) { return set_.find(bytesOf(n)).has_value(); }

 private:
  std::span<const std::uint8_t> bytesOf(const Node& n) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(n.p.w.data());
    bytes_.assign(p, p + words_ * sizeof(Word));
    for (const std::string& proto : n.protocols)
      bytes_.insert(bytes_.end(), proto.begin(), proto.end());
    return bytes_;
  }

  std::size_t words_;
  std::vector<std::uint8_t> bytes_;  // the last node's bytes, reused
  verifier::search::ByteStringSet set_;
};

std::string cellList(const std::vector<Cell>& cells) {
  std::string s;
  for (std::size_t i = 0; i < cells.size(); ++i) s += (i ? ", " : "") + geometry::toString(cells[i]);
  return s;
}

// The sites attachable in some, and in every, protocol state the rounds so far may have left.
std::pair<Bits, Bits> attachableSomeEvery(const ScheduleProblem& e, const Node& node) {
  Bits any{}, every{};
  bool first = true;
  for (const std::string& proto : node.protocols) {
    const Bits a = e.attachable(node.p, proto);
    any |= a;
    every = first ? a : every & a;
    first = false;
  }
  return {any, every};
}

// Why no valid round exists from a node; `attachable` is attachableSomeEvery of that node.
std::string stuckReasonFor(const ScheduleProblem& e, const std::pair<Bits, Bits>& attachable,
                           std::string_view rulesName) {
  const auto& [any, every] = attachable;
  if (any.count() == 0)
    return "dead end: no site of S \\ P is attachable under " + std::string(rulesName);
  if (every.count() == 0)
    return "the sites " + cellList(e.cellsOf(any)) +
           " are attachable only after some of the orders the previous round may have taken";
  return "every attachable site (" + cellList(e.cellsOf(every)) +
         ") would leave a blocked or trapped site (SPEC §3)";
}

std::vector<Cell> roundCells(const ScheduleProblem& e, const std::vector<std::size_t>& round) {
  std::vector<Cell> out;
  for (std::size_t i : round) out.push_back(e.design().cells()[i]);
  return out;
}

// The preferred valid round (ScheduleProblem::preferred) at each step; stops when stuck.
void greedy(const ScheduleProblem& e, const ScheduleOptions& o, std::string_view rulesName, Schedule& s) {
  RoundEnumerator rounds(e, o.robots);
  Node node = e.initial();
  while (node.p != e.all()) {
    std::vector<std::size_t> best;
    SubsetEntry bestEntry;
    std::uint64_t seen = 0;
    rounds.run(node, [&](const std::vector<std::size_t>& round, const SubsetEntry& full) {
      if (best.empty() || e.preferred(round, best)) {
        best = round;
        bestEntry = full;
      }
      return ++seen < o.greedyCandidates;
    });
    if (best.empty()) {
      s.complete = false;
      s.stuckStructure = e.cellsOf(node.p);
      const auto attachable = attachableSomeEvery(e, node);
      s.stuckReason = stuckReasonFor(e, attachable, rulesName);
      if (attachable.first.count() == 0) {
        s.deadEndTrace.emplace();
        for (const auto& round : s.rounds)
          s.deadEndTrace->insert(s.deadEndTrace->end(), round.begin(), round.end());
      }
      return;
    }
    s.rounds.push_back(roundCells(e, best));
    node.p = bestEntry.p;
    node.protocols = std::move(bestEntry.protocols);
    if (o.stageProgress)
      o.stageProgress("greedy schedule: cells placed", node.p.count() - 1, e.cells() - 1);
  }
  s.complete = true;
}

}  // namespace

namespace {

// Depth-first over rounds in the greedy's preference order (largest first, then row-major),
// taking only rounds that pass options.roundFeasible, backtracking when stuck.
bool feasibleSearch(const ScheduleProblem& e, const ScheduleOptions& o, Schedule& s) {
  struct Frame {
    Node node;
    std::vector<std::pair<std::vector<std::size_t>, Node>> candidates;
    std::size_t next = 0;
  };
  RoundEnumerator rounds(e, o.robots);
  auto frameFor = [&](Node node) {
    Frame f;
    rounds.run(node, [&](const std::vector<std::size_t>& round, const SubsetEntry& full) {
      f.candidates.push_back({round, Node{full.p, full.protocols}});
      return f.candidates.size() < o.greedyCandidates;
    });
    std::sort(f.candidates.begin(), f.candidates.end(),
              [&](const auto& a, const auto& b) { return e.preferred(a.first, b.first); });
    f.node = std::move(node);
    return f;
  };
  // Structures from which every candidate failed (reached again by another order of rounds).
  NodeSet dead(verifier::paddedWordsFor(e.cells()));
  std::vector<Frame> stack;
  stack.push_back(frameFor(e.initial()));
  while (!stack.empty()) {
    Frame& top = stack.back();
    if (top.node.p == e.all()) {
      s.rounds.clear();
      for (std::size_t i = 0; i + 1 < stack.size(); ++i)
        s.rounds.push_back(roundCells(e, stack[i].candidates[stack[i].next - 1].first));
      return true;
    }
    bool advanced = false;
    while (top.next < top.candidates.size()) {
      if (s.feasibilityChecks >= o.feasibilityBudget || verifier::interruptRequested()) return false;
      const auto& [round, child] = top.candidates[top.next++];
      if (dead.contains(child)) continue;
      ++s.feasibilityChecks;
      if (o.stageProgress)
        o.stageProgress("drop-aware search: rounds checked", s.feasibilityChecks,
                        o.feasibilityBudget);
      if (!o.roundFeasible(e.cellsOf(top.node.p), roundCells(e, round))) continue;
      Node next = child;
      stack.push_back(frameFor(std::move(next)));
      advanced = true;
      break;
    }
    if (!advanced) {
      dead.insert(top.node);
      stack.pop_back();
    }
  }
  return false;
}

}  // namespace

namespace {

std::string applyRound(const ScheduleProblem& e, Node& node, std::vector<std::size_t> sites,
                       const std::string& where);

// K robots from a feasible one-robot order: consecutive sites of the order are grouped into a
// round while the group is a valid round and every drop of it passes the physical check (each
// drop planned with the group's other sites already placed). After a group the structure is the
// one the sequential order reaches at the same point, so the rest of the order stays feasible and
// the result never fails where the one-robot schedule succeeded.
// Empty when the one-robot order itself has a drop that fails the check.
std::optional<Schedule> compactSequential(const ScheduleProblem& e, const ScheduleOptions& o,
                                          const Schedule& sequential) {
  Schedule s = sequential;
  s.robots = o.robots;
  s.rounds.clear();
  std::vector<std::size_t> order;
  for (const auto& round : sequential.rounds)
    for (Cell c : round) order.push_back(static_cast<std::size_t>(e.design().indexOf(c)));
  Node node = e.initial();
  for (std::size_t i = 0; i < order.size();) {
    if (o.stageProgress)
      o.stageProgress("grouping the one-robot order into rounds: sites", i, order.size());
    std::size_t len = 1;
    while (len < o.robots && i + len < order.size()) {
      std::vector<std::size_t> group(order.begin() + static_cast<std::ptrdiff_t>(i),
                                     order.begin() + static_cast<std::ptrdiff_t>(i + len + 1));
      Node trial = node;
      if (!applyRound(e, trial, group, "").empty()) break;
      ++s.feasibilityChecks;
      if (!o.roundFeasible(e.cellsOf(node.p), roundCells(e, group))) break;
      ++len;
    }
    std::vector<std::size_t> group(order.begin() + static_cast<std::ptrdiff_t>(i),
                                   order.begin() + static_cast<std::ptrdiff_t>(i + len));
    if (len == 1) {
      ++s.feasibilityChecks;
      if (!o.roundFeasible(e.cellsOf(node.p), roundCells(e, group))) return std::nullopt;
    }
    if (!applyRound(e, node, group, "").empty()) return std::nullopt;
    s.rounds.push_back(roundCells(e, group));
    i += len;
  }
  return s;
}

}  // namespace

namespace {

// What the strategies of one scheduleRounds call share: the problem, and what the strategies
// before learnt (the rule-level schedule and its first round that fails the physical check).
struct ScheduleRun {
  const ScheduleProblem& e;
  const geometry::ShapeMap& design;
  const verifier::RuleSet& rules;
  std::string_view rulesName;
  const ScheduleOptions& options;
  std::optional<Schedule> best;  // the schedule so far
  bool ruleLevelSettled = false;  // greedy met the bound, or the exact search cannot run
  std::optional<Schedule> ruleLevel;  // the rule-level schedule, once the physical check failed
  std::size_t failingRound = 0;       // its first round that fails options.roundFeasible
  bool repaired = false;              // the drop-aware search found a schedule
};

// The preferred valid round at each step (greedy()).
std::optional<Schedule> tryGreedy(ScheduleRun& run, std::uint64_t budget) {
  Schedule s;
  s.rules = std::string(run.rulesName);
  s.robots = run.options.robots;
  const std::size_t n = run.design.size();
  s.lowerBound = (n - 1 + run.options.robots - 1) / run.options.robots;
  ScheduleOptions o = run.options;
  o.greedyCandidates = budget;
  greedy(run.e, o, run.rulesName, s);
  s.method = ScheduleMethod::Greedy;
  s.provenance.strategy = ScheduleStrategy::Greedy;
  s.provenance.budget = budget;
  if (s.complete && s.rounds.size() == s.lowerBound) {
    s.optimal = true;
    s.note = "the greedy schedule meets the lower bound ceil((n - 1) / K) = " +
             std::to_string(s.lowerBound);
    run.ruleLevelSettled = true;
  } else if (n > run.options.exactMaxCells) {
    s.note = "greedy: the design has " + std::to_string(n) + " cells, more than the " +
             std::to_string(run.options.exactMaxCells) + " the exact search takes";
    run.ruleLevelSettled = true;
  }
  return s;
}

// Breadth-first search for fewer rounds than the greedy's (planner/ScheduleModel.h): a shorter schedule, or a
// proof that the greedy's is optimal or that none is complete; when its state budget runs out, the
// greedy's schedule says so.
std::optional<Schedule> tryExact(ScheduleRun& run, std::uint64_t budget) {
  if (run.ruleLevelSettled) return std::nullopt;
  run.ruleLevelSettled = true;
  const Schedule greedySchedule = *run.best;
  Schedule s = greedySchedule;
  ScheduleOptions o = run.options;
  o.maxStates = budget;
  const std::size_t best =
      s.complete ? s.rounds.size() : std::numeric_limits<std::size_t>::max();
  const ExactResult exact = exactSchedule(run.e, o, best);
  s.statesExplored = exact.states;
  s.budgetHit = exact.limit != verifier::Limit::None;
  s.budgetLimit = exact.limit;
  const bool shorter = exact.found;
  if (shorter) s.rounds = exact.rounds;
  if (!s.budgetHit) s.provenance = {ScheduleStrategy::Exact, budget, s.statesExplored, {}};
  if (shorter) {
    s.method = ScheduleMethod::Exact;
    s.complete = true;
    s.optimal = true;
    s.stuckStructure.clear();
    s.stuckReason.clear();
    s.deadEndTrace.reset();
    s.note = "exact: breadth-first search over " + std::to_string(s.statesExplored) +
             " partial structures" +
             (greedySchedule.complete
                  ? " (greedy needed " + std::to_string(greedySchedule.rounds.size()) + " rounds)"
                  : " (greedy got stuck)");
    return s;
  }
  s.rounds = greedySchedule.rounds;
  if (s.budgetHit) {
    switch (exact.limit) {
      case verifier::Limit::Memory:
        s.note = "greedy: the exact search stopped at its memory limit of " +
                 std::to_string(o.maxMemoryBytes) + " bytes";
        break;
      case verifier::Limit::Time:
        s.note = "greedy: the exact search stopped at its time limit";
        break;
      case verifier::Limit::Interrupted:
        s.note = "greedy: the exact search was interrupted";
        break;
      default:
        s.note = "greedy: the exact search stopped at its budget of " + std::to_string(budget) +
                 " states";
    }
    return s;  // the greedy's rounds, and its provenance, are kept
  }
  s.method = ScheduleMethod::Exact;
  if (s.complete) {
    s.optimal = true;
    s.note = "exact: breadth-first search over " + std::to_string(s.statesExplored) +
             " partial structures found no schedule shorter than the greedy one";
  } else {
    s.provenImpossible = true;
    s.note = "exact: breadth-first search over " + std::to_string(s.statesExplored) +
             " partial structures found no complete schedule";
  }
  return s;
}

// The physical check of every round of the rule-level schedule; when one fails, the depth-first
// drop-aware search (feasibleSearch) for a schedule whose every round passes. Keeps the
// rule-level schedule, with a note, when that search finds none.
std::optional<Schedule> tryDropAwareSearch(ScheduleRun& run, std::uint64_t budget) {
  const ScheduleOptions& options = run.options;
  if (!options.roundFeasible || !run.best->complete) return std::nullopt;
  Schedule s = *run.best;
  Bits p = run.e.initial().p;
  std::size_t failing = 0;
  for (std::size_t r = 0; r < s.rounds.size() && failing == 0; ++r) {
    ++s.feasibilityChecks;
    if (options.stageProgress)
      options.stageProgress("checking the drops of the schedule: rounds", r, s.rounds.size());
    if (!options.roundFeasible(run.e.cellsOf(p), s.rounds[r])) failing = r + 1;
    for (Cell c : s.rounds[r]) p.set(static_cast<std::size_t>(run.design.indexOf(c)));
  }
  if (failing == 0) return s;
  run.ruleLevel = s;
  run.failingRound = failing;
  Schedule t = s;
  t.dropAware = true;
  // With several robots the depth-first repair can wander among exponentially many pairings;
  // give it a small budget, then build from the one-robot schedule instead (tryCompaction).
  ScheduleOptions dfsOptions = options;
  dfsOptions.feasibilityBudget =
      options.robots > 1 ? std::min<std::uint64_t>(budget, 2000) : budget;
  run.repaired = feasibleSearch(run.e, dfsOptions, t);
  if (!run.repaired) {
    s.dropAware = true;
    s.feasibilityChecks = t.feasibilityChecks;
    s.note += "; round " + std::to_string(failing) +
              " has a drop that cannot be planned (no collision-free approach while the round's "
              "other blocks are placed), and the drop-aware search found no schedule whose "
              "every drop can be planned (" +
              std::to_string(t.feasibilityChecks) + " rounds checked)";
    return s;  // the rule-level rounds, and their provenance, are kept
  }
  t.method = ScheduleMethod::Greedy;
  t.optimal = t.rounds.size() == s.lowerBound || (s.optimal && t.rounds.size() == s.rounds.size());
  t.note = "drop-aware search: round " + std::to_string(failing) + " of the " +
           toString(s.method) + " schedule (" + std::to_string(s.rounds.size()) +
           " rounds when drops are not planned) has a drop that cannot be planned, so the "
           "rounds were searched again taking only rounds whose every drop can be planned (" +
           std::to_string(t.feasibilityChecks) + " rounds checked): " +
           (t.optimal ? "optimal, " + std::string(t.rounds.size() == s.lowerBound
                                                       ? "it meets the lower bound"
                                                       : "as many rounds as the exact schedule")
                      : "not proven optimal");
  t.provenance = {ScheduleStrategy::DropAwareSearch, dfsOptions.feasibilityBudget,
                  t.feasibilityChecks, {}};
  return t;
}

// K robots: the one-robot drop-feasible schedule grouped into rounds (compactSequential), kept
// when the drop-aware search found nothing or more rounds.
std::optional<Schedule> tryCompaction(ScheduleRun& run, std::uint64_t) {
  const ScheduleOptions& options = run.options;
  if (!run.ruleLevel || options.robots <= 1) return std::nullopt;
  const Schedule& s = *run.ruleLevel;
  ScheduleOptions one = options;
  one.robots = 1;
  one.progress = nullptr;
  if (options.stageProgress)
    one.stageProgress = [&options](std::string_view stage, std::uint64_t done,
                                   std::uint64_t total) {
      options.stageProgress("one-robot order, " + std::string(stage), done, total);
    };
  const Schedule sequential = scheduleRounds(run.design, run.rules, run.rulesName, one);
  if (!sequential.complete) return std::nullopt;
  std::optional<Schedule> compacted = compactSequential(run.e, options, sequential);
  if (!compacted) return std::nullopt;
  Schedule& c = *compacted;
  c.feasibilityChecks += run.best->feasibilityChecks + sequential.feasibilityChecks;
  if (run.repaired && c.rounds.size() >= run.best->rounds.size()) return std::nullopt;
  c.dropAware = true;
  c.method = ScheduleMethod::Greedy;
  c.lowerBound = s.lowerBound;
  c.optimal = c.rounds.size() == s.lowerBound;
  c.note = "drop-aware: round " + std::to_string(run.failingRound) + " of the " +
           toString(s.method) + " schedule (" + std::to_string(s.rounds.size()) +
           " rounds when drops are not planned) has a drop that cannot be planned, so the order "
           "one robot builds with every drop planned was grouped into rounds of up to " +
           std::to_string(options.robots) + " sites whose drops can all be planned together (" +
           std::to_string(c.rounds.size()) + " rounds; at least " +
           std::to_string(s.lowerBound) + " for " + std::to_string(options.robots) + " robots)";
  c.provenance = {ScheduleStrategy::OneRobotCompaction, 0, c.feasibilityChecks, {}};
  return c;
}

// The strategies, in the order they run. Each may replace the schedule so far; the budget it is
// given is the ScheduleOptions field named here.
struct StrategyEntry {
  ScheduleStrategy strategy;
  std::uint64_t ScheduleOptions::*budget;  // nullptr: none
  std::optional<Schedule> (*tryBuild)(ScheduleRun&, std::uint64_t budget);
};
constexpr StrategyEntry kStrategies[] = {
    {ScheduleStrategy::Greedy, &ScheduleOptions::greedyCandidates, &tryGreedy},
    {ScheduleStrategy::Exact, &ScheduleOptions::maxStates, &tryExact},
    {ScheduleStrategy::DropAwareSearch, &ScheduleOptions::feasibilityBudget, &tryDropAwareSearch},
    {ScheduleStrategy::OneRobotCompaction, nullptr, &tryCompaction},
};

}  // namespace

Schedule scheduleRounds(const geometry::ShapeMap& design, const verifier::RuleSet& rules,
                        std::string_view rulesName, const ScheduleOptions& options) {
  if (options.robots == 0) throw std::invalid_argument("the number of robots must be at least 1");
  const ScheduleProblem e(design, rules);
  ScheduleRun run{e, design, rules, rulesName, options, std::nullopt, false, std::nullopt, 0, false};
  std::vector<ScheduleStrategy> tried;
  for (const StrategyEntry& entry : kStrategies) {
    const std::uint64_t budget = entry.budget ? options.*entry.budget : 0;
    std::optional<Schedule> s = entry.tryBuild(run, budget);
    if (!s) continue;
    tried.push_back(entry.strategy);
    run.best = std::move(s);
  }
  Schedule result = std::move(*run.best);
  result.provenance.tried = std::move(tried);
  return result;
}

namespace {

// Applies the round `sites` (design indices) to `node` when it is a valid round there: every
// permutation, from every protocol state the earlier rounds may have left, attaches site after
// site without a blocked or trapped structure. Returns "" and advances `node`, or says why not
// (prefixed by `where`) and leaves `node` alone.
std::string applyRound(const ScheduleProblem& e, Node& node, std::vector<std::size_t> sites,
                       const std::string& where) {
  std::sort(sites.begin(), sites.end());
  std::vector<std::string> after;
  do {
    for (const std::string& start : node.protocols) {
      Bits p = node.p;
      std::string proto = start;
      for (std::size_t site : sites) {
        if (!e.attachable(p, proto).test(site))
          return where + ": " + geometry::toString(e.design().cells()[site]) +
                 " is not attachable after " + cellList(e.cellsOf(p));
        proto = e.attach(p, proto, site);
        p.set(site);
        if (e.violates(p))
          return where + ": attaching " + geometry::toString(e.design().cells()[site]) +
                 " leaves a blocked or trapped site";
      }
      after.push_back(proto);
    }
  } while (std::next_permutation(sites.begin(), sites.end()));
  for (std::size_t site : sites) node.p.set(site);
  std::sort(after.begin(), after.end());
  after.erase(std::unique(after.begin(), after.end()), after.end());
  node.protocols = std::move(after);
  return "";
}

}  // namespace

std::string checkSchedule(const geometry::ShapeMap& design, const verifier::RuleSet& rules,
                          unsigned robots, const std::vector<std::vector<Cell>>& rounds) {
  const ScheduleProblem e(design, rules);
  Node node = e.initial();
  for (std::size_t r = 0; r < rounds.size(); ++r) {
    const std::string where = "round " + std::to_string(r + 1);
    if (rounds[r].empty() || rounds[r].size() > robots)
      return where + " has " + std::to_string(rounds[r].size()) + " sites, not 1 to " +
             std::to_string(robots);
    std::vector<std::size_t> sites;
    for (Cell c : rounds[r]) {
      const int i = design.indexOf(c);
      if (i < 0 || node.p.test(static_cast<std::size_t>(i)) ||
          std::find(sites.begin(), sites.end(), static_cast<std::size_t>(i)) != sites.end())
        return where + ": " + geometry::toString(c) + " is not an empty design site";
      sites.push_back(static_cast<std::size_t>(i));
    }
    if (std::string why = applyRound(e, node, std::move(sites), where); !why.empty()) return why;
  }
  if (node.p != e.all()) return "the schedule does not complete the design";
  return "";
}

}  // namespace cairn::planner
