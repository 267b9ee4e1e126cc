#pragma once
// The exhaustive scheduler of robot-level verification: breadth-first search
// over every interleaving of K robots' single steps, from a step machine's initial state, with
// states deduplicated by their canonical bytes, parent links for shortest traces, and the whole
// transition graph kept so that liveness ("from every reachable state a complete state is
// reachable") can be decided afterwards by backward reachability.
//
// Why not verifier/LayeredSearch.h: that engine's contract (verifier/Model.h) is that every
// transition advances a layer, so the state graph is a DAG and earlier layers can be dropped.
// Robot steps that only walk do not advance, the walk graph has cycles (a robot circling the
// perimeter), and liveness needs backward reachability over the whole graph, so neither the
// layer discipline nor the dropped layers fit. The hot loop is a template over the machine; the
// graph analysis (liveness, traces) is plain code in InterleavingSearch.cpp.
//
// A machine M (planner/Swarm.h is the real one; tests use toy machines) provides
//
//   struct State;                       // a value type
//   struct Successor { State state; std::string label; };
//   State initial() const;
//   void encode(const State&, std::vector<std::uint8_t>& out) const;  // canonical bytes:
//                                       // equal states, equal bytes; distinct states, distinct
//   std::size_t robots() const;
//   // every result of ONE step of robot r, one per nondeterministic choice, in a fixed order
//   // (the same state gives the same list): a trace is replayed by its (robot, choice) indices
//   void successors(const State&, std::size_t r, std::vector<Successor>& out) const;
//   // optional: the same with a 4th argument `false` that may leave the labels empty
//   bool complete(const State&) const;  // the goal: the structure equals the design
//
// Complete states are goals: they are recorded and not expanded (what robots do after the
// design is finished is not a question this search asks).

#include <algorithm>
#include <chrono>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <deque>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "verifier/Interrupt.h"
#include "verifier/MemoryBudget.h"
#include "verifier/SearchTypes.h"

namespace cairn::planner {

template <class M>
concept InterleavingMachine =
    requires(const M& m, const typename M::State& s, std::size_t r,
             std::vector<std::uint8_t>& bytes, std::vector<typename M::Successor>& out) {
      { m.initial() } -> std::convertible_to<typename M::State>;
      m.encode(s, bytes);
      { m.robots() } -> std::convertible_to<std::size_t>;
      m.successors(s, r, out);
      { m.complete(s) } -> std::convertible_to<bool>;
      requires std::same_as<std::remove_cvref_t<decltype(out.front().state)>, typename M::State>;
      requires std::convertible_to<decltype(out.front().label), std::string>;
    };

// A set of byte strings numbered 0, 1, 2, ... in insertion order: one arena of the bytes (with
// offsets only once two lengths differ: a machine with fixed-size encodings pays none) and an
// open-addressing table of ids with an 8-bit hash tag beside each, so that most probes never
// touch the arena. About (bytes + 5 / load) bytes a state.
class ByteStateSet {
 public:
  // The id of `bytes`, and whether it was new. Ids are dense and never change.
  std::pair<std::uint32_t, bool> insert(std::span<const std::uint8_t> bytes);
  std::optional<std::uint32_t> find(std::span<const std::uint8_t> bytes) const;
  std::size_t size() const { return count_; }
  std::span<const std::uint8_t> bytesOf(std::uint32_t id) const;
  std::uint64_t memoryBytes() const;

 private:
  static std::uint64_t hashOf(std::span<const std::uint8_t> bytes);
  void grow();
  std::size_t fixedSize_ = 0;  // the common length while every record has it
  bool variable_ = false;
  std::size_t count_ = 0;
  std::vector<std::uint8_t> arena_;
  std::vector<std::uint64_t> offsets_;  // count_ + 1 entries once variable_
  std::vector<std::uint32_t> slots_;    // id + 1; 0 is empty
  std::vector<std::uint8_t> tags_;
};

// What the safety checker found in one state: bits of the caller's choosing (planner/
// RobotVerifier.h uses one per property), at most 5 of them.
using SafetyMask = std::uint8_t;
inline constexpr unsigned kMaxSafetyBits = 5;

// The explored transition graph. State 0 is the initial state; ids follow discovery order, so
// they are sorted by BFS depth and the parent chain of a state is a shortest path to it.
struct InterleavingGraph {
  enum Flag : std::uint8_t {
    kComplete = 1,  // the machine says complete (a goal; not expanded)
    kExpanded = 2,  // all successors recorded
    kTerminal = 4,  // expanded, and no robot can act
  };
  static constexpr unsigned kSafetyShift = 3;  // the checker's mask, in the upper 5 bits

  std::vector<std::uint32_t> parent;  // parent[0] == 0
  // The step from the parent: robot << 24 | index of the successor in successors(parent, robot).
  std::vector<std::uint32_t> via;
  std::vector<std::uint8_t> flags;
  // Successor ids of expanded state i: edges[edgeBegin[i] .. edgeBegin[i + 1]); states are
  // expanded in id order, so edgeBegin has one entry per expanded state plus one.
  std::vector<std::uint64_t> edgeBegin{0};
  std::vector<std::uint32_t> edges;
  std::vector<std::uint64_t> depthStates;  // distinct states first reached at each depth
  // The caller's progress measure of each state (Swarm: blocks attached); an edge between two
  // levels is a progress step. All zero when the caller gives none.
  std::vector<std::uint16_t> level;

  std::size_t size() const { return flags.size(); }
  std::size_t expanded() const { return edgeBegin.size() - 1; }
  bool complete(std::uint32_t s) const { return flags[s] & kComplete; }
  bool terminal(std::uint32_t s) const { return flags[s] & kTerminal; }
  SafetyMask safety(std::uint32_t s) const {
    return static_cast<SafetyMask>(flags[s] >> kSafetyShift);
  }
  // The (robot, choice) steps from the initial state to s, in order.
  std::vector<std::pair<std::size_t, std::size_t>> stepsTo(std::uint32_t s) const;
  std::uint64_t memoryBytes() const;
};

struct InterleavingOptions {
  std::uint64_t maxStates = 0;       // 0: no limit; distinct states
  std::uint64_t maxMemoryBytes = 0;  // 0: no limit; the state set, the graph and the frontier
  double timeLimitSeconds = 0;       // 0: no limit
  // Called at most every progressInterval seconds once the search has run progressDelay
  // seconds; `layer` is the BFS depth being expanded.
  std::function<void(const verifier::SearchProgress&)> progress;
  double progressDelay = 1.0;
  double progressInterval = 0.5;
};

struct InterleavingResult {
  InterleavingGraph graph;
  std::uint64_t transitions = 0;  // (state, robot, choice) triples of the expanded states
  verifier::Limit limit = verifier::Limit::None;
  std::size_t depth = 0;  // BFS depth reached (the deepest state's distance from the initial)
  std::uint64_t peakMemoryBytes = 0;
  double seconds = 0;
  bool finished() const { return limit == verifier::Limit::None; }
};

// Breadth-first over every interleaving (at most 255 robots and 2^24 choices per step; more
// robots throw std::length_error). `safety(state)` returns the SafetyMask of a state and
// `level(state)` its progress measure (both called once, when the state is first reached;
// violating states are still expanded, so that the graph and its counts are the whole reachable
// state space). Stops early only at a limit.
template <InterleavingMachine M, class Safety, class Level>
InterleavingResult exploreInterleavings(const M& machine, Safety&& safety, Level&& level,
                                        const InterleavingOptions& options);
// The same without a progress measure.
template <InterleavingMachine M, class Safety>
InterleavingResult exploreInterleavings(const M& machine, Safety&& safety,
                                        const InterleavingOptions& options) {
  return exploreInterleavings(
      machine, std::forward<Safety>(safety),
      [](const typename M::State&) { return std::uint16_t{0}; }, options);
}

// Which states can reach a complete state (backward reachability over the explored edges): the
// "EF complete" of every state. \pre result.finished() (otherwise unexpanded states would be
// judged on a partial graph); returns one flag per state.
std::vector<bool> canComplete(const InterleavingGraph& graph);
// Which states can still make progress: reach an edge between two levels. A state that cannot
// is stuck for good (a deadlock, or robots walking round forever without attaching).
// \pre result.finished()
std::vector<bool> canProgress(const InterleavingGraph& graph);

// Replays `steps` ((robot, choice) pairs, as InterleavingGraph::stepsTo gives) from the initial
// state: every successor taken, in order. Throws std::logic_error if a step does not exist
// (the machine is not deterministic in its successor order, or the steps are not its own).
template <InterleavingMachine M>
std::vector<typename M::Successor> replaySteps(
    const M& machine, const std::vector<std::pair<std::size_t, std::size_t>>& steps);

// ---------------------------------------------------------------------------------------------

template <InterleavingMachine M, class Safety, class Level>
InterleavingResult exploreInterleavings(const M& machine, Safety&& safety, Level&& level,
                                        const InterleavingOptions& options) {
  using Clock = std::chrono::steady_clock;
  using State = typename M::State;
  using Successor = typename M::Successor;
  const auto start = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };

  InterleavingResult result;
  InterleavingGraph& g = result.graph;
  ByteStateSet seen;
  std::deque<State> frontier;  // the states reached and not yet expanded, in id order
  std::vector<std::uint8_t> bytes;
  std::vector<Successor> out;
  const std::size_t robots = machine.robots();
  // The step from a parent is packed as robot << 24 | choice.
  if (robots > 255) throw std::length_error("the interleaving search takes at most 255 robots");

  auto memory = [&] {
    return seen.memoryBytes() + g.memoryBytes() + frontier.size() * sizeof(State) +
           out.capacity() * sizeof(Successor);
  };
  // The id of `s`, recording it when it is new.
  auto add = [&](const State& s, std::uint32_t parent, std::uint32_t via,
                 std::size_t depth) -> std::uint32_t {
    bytes.clear();
    machine.encode(s, bytes);
    const auto [id, fresh] = seen.insert(bytes);
    if (!fresh) return id;
    std::uint8_t f = 0;
    if (machine.complete(s)) f |= InterleavingGraph::kComplete;
    f |= static_cast<std::uint8_t>(static_cast<SafetyMask>(safety(s)) & 0x1f)
         << InterleavingGraph::kSafetyShift;
    g.parent.push_back(parent);
    g.via.push_back(via);
    g.flags.push_back(f);
    g.level.push_back(static_cast<std::uint16_t>(level(s)));
    if (g.depthStates.size() <= depth) g.depthStates.resize(depth + 1, 0);
    ++g.depthStates[depth];
    if (!(f & InterleavingGraph::kComplete)) frontier.push_back(s);
    return id;
  };

  add(machine.initial(), 0, 0, 0);
  std::uint32_t next = 0;           // the state being expanded
  std::uint64_t levelEnd = 1;       // first id of the next depth
  std::size_t depth = 0;            // depth of state `next`
  double nextProgress = options.progressDelay;
  std::uint64_t sinceCheck = 0;
  for (; next < g.size(); ++next) {
    while (next >= levelEnd) {
      ++depth;
      levelEnd = g.size();
    }
    if (g.complete(next)) {  // a goal: no edges
      g.edgeBegin.push_back(g.edges.size());
      continue;
    }
    if (++sinceCheck >= 256) {
      sinceCheck = 0;
      const double t = elapsed();
      const std::uint64_t mem = memory();
      result.peakMemoryBytes = std::max(result.peakMemoryBytes, mem);
      if (options.timeLimitSeconds > 0 && t > options.timeLimitSeconds) {
        result.limit = verifier::Limit::Time;
        break;
      }
      if (verifier::interruptRequested()) {
        result.limit = verifier::Limit::Interrupted;
        break;
      }
      // Its own count misses allocator slack and vector growth: the resident set is the bound.
      if (options.maxMemoryBytes > 0 &&
          (mem > options.maxMemoryBytes ||
           verifier::residentAtLeast(options.maxMemoryBytes - options.maxMemoryBytes / 16))) {
        result.limit = verifier::Limit::Memory;
        break;
      }
      if (options.progress && t >= nextProgress) {
        options.progress({depth, g.size(), t, mem, {}});
        nextProgress = t + options.progressInterval;
      }
    }
    const State s = std::move(frontier.front());
    frontier.pop_front();
    bool any = false;
    bool stopped = false;
    const std::size_t edgesBefore = g.edges.size();
    for (std::size_t r = 0; r < robots && !stopped; ++r) {
      out.clear();
      // Labels are for traces, which replaySteps rebuilds: skip them here when the machine can.
      if constexpr (requires { machine.successors(s, r, out, false); })
        machine.successors(s, r, out, false);
      else
        machine.successors(s, r, out);
      for (std::size_t c = 0; c < out.size(); ++c) {
        if (options.maxStates > 0 && g.size() >= options.maxStates) {
          // Only a new state would exceed the limit; an edge to a known one is fine.
          bytes.clear();
          machine.encode(out[c].state, bytes);
          if (!seen.find(bytes)) {
            stopped = true;
            break;
          }
        }
        const auto id = add(out[c].state, next, static_cast<std::uint32_t>(r << 24 | c), depth + 1);
        g.edges.push_back(id);
        any = true;
      }
    }
    if (stopped) {
      g.edges.resize(edgesBefore);  // this state stays unexpanded
      result.limit = verifier::Limit::States;
      break;
    }
    result.transitions += g.edges.size() - edgesBefore;
    g.flags[next] |= InterleavingGraph::kExpanded | (any ? 0 : InterleavingGraph::kTerminal);
    g.edgeBegin.push_back(g.edges.size());
  }
  result.depth = g.depthStates.empty() ? 0 : g.depthStates.size() - 1;
  result.peakMemoryBytes = std::max(result.peakMemoryBytes, memory());
  result.seconds = elapsed();
  return result;
}

template <InterleavingMachine M>
std::vector<typename M::Successor> replaySteps(
    const M& machine, const std::vector<std::pair<std::size_t, std::size_t>>& steps) {
  std::vector<typename M::Successor> taken;
  std::vector<typename M::Successor> out;
  typename M::State s = machine.initial();
  for (const auto& [robot, choice] : steps) {
    out.clear();
    if (robot < machine.robots()) machine.successors(s, robot, out);
    if (choice >= out.size())
      throw std::logic_error("replay: robot " + std::to_string(robot) + " has no step " +
                             std::to_string(choice) + " here");
    taken.push_back(out[choice]);
    s = out[choice].state;
  }
  return taken;
}

}  // namespace cairn::planner
