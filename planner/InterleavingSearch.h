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
// layer discipline nor the dropped layers fit. What it shares with the layered search: the
// limits and the progress report (verifier/SearchLimits.h) and the thread team (verifier/
// ThreadTeam.h). Each BFS depth is expanded a slice at a time: the threads expand and encode
// the slice's states in parallel, one thread numbers the new successors in the order a
// sequential search meets them, and the threads classify the new states in parallel; so ids,
// counts and traces are the same for every thread count. The hot loop is a template over the
// machine; the graph analysis (liveness, traces) is plain code in InterleavingSearch.cpp.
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
//   // optional: Successor::joined; a successor with it set is one the adversary, not the
//   // scheduler, chooses between it and the one before it in the same list (a run of joined
//   // successors is one choice of the scheduler's: InterleavingGraph::joined)
//   // optional, with joined: Successor::orElse; a successor with it set is another the
//   // scheduler may take for the same choice of the adversary's as the one before it (an
//   // answer with several steps: InterleavingGraph::orElse)
//   bool complete(const State&) const;  // the goal: the structure equals the design
//   // optional: the state of its bytes (encode's inverse, up to what encode merges); the search
//   // then keeps no state objects, only the bytes
//   void decode(std::span<const std::uint8_t>, State&) const;
//   // optional, for a machine whose encode merges symmetric states: how many states the bytes
//   // stand for (InterleavingGraph::orbit)
//   std::uint16_t orbit(std::span<const std::uint8_t>) const;
//
// Complete states are goals: they are recorded and not expanded (what robots do after the
// design is finished is not a question this search asks).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "verifier/Interrupt.h"
#include "verifier/MemoryBudget.h"
#include "verifier/SearchLimits.h"
#include "verifier/SearchTypes.h"
#include "verifier/ThreadTeam.h"
#include "verifier/search/HashSet.h"
#include "verifier/search/LimitGuard.h"
#include "verifier/search/MemoryMargin.h"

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

// The state set: byte strings numbered 0, 1, 2, ... in insertion order, in the search kit's
// hash set (verifier/search/HashSet.h: an arena of the bytes, a table of ids with 8-bit tags).
using ByteStateSet = verifier::search::ByteStringSet;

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
  // For a machine whose successors can be joined (see above), one flag per edge: edges[e] is
  // joined to edges[e - 1], so that the scheduler's choice is the whole run and the adversary
  // picks within it (canForceComplete). Empty for a machine without joined successors.
  std::vector<bool> joined;
  // For a machine whose successors can be joined and offered together, one flag per edge:
  // edges[e] is another target of the adversary's answer that edges[e - 1] belongs to, so that
  // the answer is won once any of its targets is. Empty for a machine without them.
  std::vector<bool> orElse;
  std::vector<std::uint64_t> depthStates;  // distinct states first reached at each depth
  // The caller's progress measure of each state (Swarm: blocks attached); an edge between two
  // levels is a progress step. All zero when the caller gives none.
  std::vector<std::uint16_t> level;
  // Under a machine's symmetry reduction (its optional orbit()), the states each stored state
  // stands for; empty otherwise.
  std::vector<std::uint16_t> orbit;

  std::size_t size() const { return flags.size(); }
  std::size_t expanded() const { return edgeBegin.size() - 1; }
  bool complete(std::uint32_t s) const { return flags[s] & kComplete; }
  bool terminal(std::uint32_t s) const { return flags[s] & kTerminal; }
  SafetyMask safety(std::uint32_t s) const {
    return static_cast<SafetyMask>(flags[s] >> kSafetyShift);
  }
  // The states from the initial one (id 0) to s along the parent links, the initial one first.
  std::vector<std::uint32_t> statesTo(std::uint32_t s) const;
  // The (robot, choice) steps from the initial state to s, in order: the steps into each of
  // statesTo(s) after the first.
  std::vector<std::pair<std::size_t, std::size_t>> stepsTo(std::uint32_t s) const;
  std::uint64_t memoryBytes() const;
};

// The shared limits (verifier/SearchLimits.h): maxStates counts distinct states (the stored
// ones: under a machine's reduction, one per class), maxMemoryBytes bounds the state set, the
// graph and the resident set; progress reports give the BFS depth being expanded as `layer`.
struct InterleavingOptions : verifier::SearchLimits {
  unsigned threads = 2;  // expansion threads (0: one); the results do not depend on them
};

struct InterleavingResult {
  InterleavingGraph graph;
  std::uint64_t transitions = 0;  // (state, robot, choice) triples of the expanded states
  verifier::Limit limit = verifier::Limit::None;
  std::size_t depth = 0;  // BFS depth reached (the deepest state's distance from the initial)
  std::uint64_t peakMemoryBytes = 0;
  std::uint64_t storedStateBytes = 0;  // the state set's encodings, all states together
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
// Which states can force a complete state in the game where the scheduler picks a choice of a
// state, the adversary one of the choice's answers, and the scheduler one of the answer's
// targets: the attractor of the complete states. A choice is a run of joined edges
// (InterleavingGraph::joined), an answer a run of edges each with orElse after its first
// (InterleavingGraph::orElse); without the flags every edge is a choice of one answer of one
// target. A state is won once one of its choices is, a choice once all its answers are, an
// answer once one of its targets is; a state without successors is won only if complete.
// \pre result.finished()
std::vector<bool> canForceComplete(const InterleavingGraph& graph);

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
  using State = typename M::State;
  using Successor = typename M::Successor;
  using Bytes = std::span<const std::uint8_t>;
  constexpr bool kDecodes = requires(const M& m, Bytes b, State& s) { m.decode(b, s); };
  constexpr bool kOrbits = requires(const M& m, Bytes b) { m.orbit(b); };
  constexpr bool kJoins = requires(const Successor& x) { x.joined; };
  constexpr bool kOffers = kJoins && requires(const Successor& x) { x.orElse; };
  verifier::search::LimitGuard guard(options);
  auto elapsed = [&] { return guard.elapsed(); };

  InterleavingResult result;
  InterleavingGraph& g = result.graph;
  ByteStateSet seen;
  const std::size_t robots = machine.robots();
  // The step from a parent is packed as robot << 24 | choice.
  if (robots > 255) throw std::length_error("the interleaving search takes at most 255 robots");
  verifier::ThreadTeam team(options.threads == 0 ? 1 : options.threads);
  // A machine that cannot decode its bytes keeps the states of the layer being expanded and of
  // the next one; one that can is expanded from the state set itself.
  std::vector<State> frontier, nextFrontier;

  // Phase A's output for a run of consecutive parents, in their order.
  struct Pending {  // the hash first and the flags last: 24 bytes, as without them
    std::uint64_t hash;
    std::uint32_t offset, length, via;
    bool joined, orElse;
  };
  struct Chunk {
    std::uint32_t first = 0, count = 0;
    bool done = false;                // every parent of the chunk was expanded
    std::vector<std::uint8_t> bytes;  // the successors' encodings, back to back
    std::vector<Pending> successors;
    std::vector<std::uint32_t> ends;  // per parent: the end of its successors
    std::vector<State> states;        // the successors themselves, without decode()
  };
  struct Scratch {
    std::vector<Successor> out;
    State state{};
  };
  std::vector<Scratch> scratch(team.size());
  std::atomic<int> stoppedBy{static_cast<int>(verifier::Limit::None)};
  auto stopWith = [&](verifier::Limit l) {
    int none = static_cast<int>(verifier::Limit::None);
    stoppedBy.compare_exchange_strong(none, static_cast<int>(l));
  };
  auto memory = [&] { return seen.memoryBytes() + g.memoryBytes(); };

  // Fills in what is known of a state from itself alone: complete, the safety mask, the level
  // and the orbit. Threads classify distinct states.
  auto classify = [&](std::uint32_t id, const State& s) {
    std::uint8_t f = 0;
    if (machine.complete(s)) f |= InterleavingGraph::kComplete;
    f |= static_cast<std::uint8_t>(static_cast<SafetyMask>(safety(s)) & 0x1f)
         << InterleavingGraph::kSafetyShift;
    g.flags[id] = f;
    g.level[id] = static_cast<std::uint16_t>(level(s));
    if constexpr (kOrbits) g.orbit[id] = machine.orbit(seen.bytesOf(id));
  };
  auto record = [&](std::uint32_t parent, std::uint32_t via, std::size_t depth) {
    g.parent.push_back(parent);
    g.via.push_back(via);
    g.flags.push_back(0);
    g.level.push_back(0);
    if constexpr (kOrbits) g.orbit.push_back(1);
    if (g.depthStates.size() <= depth) g.depthStates.resize(depth + 1, 0);
    ++g.depthStates[depth];
  };

  {
    const State s0 = machine.initial();
    std::vector<std::uint8_t> bytes;
    machine.encode(s0, bytes);
    seen.insert(bytes);
    record(0, 0, 0);
    classify(0, s0);
    if constexpr (!kDecodes) frontier.push_back(s0);
  }

  // Layer by layer, a slice of parents at a time: A expands the slice in parallel into chunks,
  // B numbers the successors in the order a sequential breadth-first search meets them (so that
  // ids, parents and counterexamples do not depend on the threads), C classifies the new states
  // in parallel.
  constexpr std::uint32_t kChunk = 64;
  constexpr std::uint32_t kSlice = 1u << 15;
  std::uint32_t levelBegin = 0, levelEnd = 1;
  std::size_t depth = 0;
  bool stop = false;
  while (levelBegin < levelEnd && !stop) {
    for (std::uint32_t sliceBegin = levelBegin; sliceBegin < levelEnd && !stop;) {
      const std::uint32_t sliceEnd = std::min<std::uint32_t>(levelEnd, sliceBegin + kSlice);
      std::vector<Chunk> chunks((sliceEnd - sliceBegin + kChunk - 1) / kChunk);
      std::atomic<std::size_t> nextChunk{0};
      const std::uint64_t memoryNow = memory();
      result.peakMemoryBytes = std::max(result.peakMemoryBytes, memoryNow);
      team.run([&](unsigned t) {
        Scratch& sc = scratch[t];
        for (;;) {
          if (stoppedBy.load(std::memory_order_relaxed) != 0) return;
          const std::size_t c = nextChunk.fetch_add(1, std::memory_order_relaxed);
          if (c >= chunks.size()) return;
          const double now = elapsed();
          verifier::Limit l = options.clock(now);
          // Its own count misses allocator slack and vector growth: the resident set is the
          // bound.
          if (l == verifier::Limit::None && options.maxMemoryBytes > 0 &&
              (memoryNow > options.maxMemoryBytes ||
               guard.memoryNear()))
            l = verifier::Limit::Memory;
          if (l != verifier::Limit::None) {
            stopWith(l);
            return;
          }
          if (t == 0)
            guard.progressAt(now, [&] { return verifier::SearchProgress{depth, g.size(), now, memoryNow, {}}; });
          Chunk& ch = chunks[c];
          ch.first = sliceBegin + static_cast<std::uint32_t>(c) * kChunk;
          ch.count = std::min(kChunk, sliceEnd - ch.first);
          for (std::uint32_t id = ch.first; id < ch.first + ch.count; ++id) {
            if (!g.complete(id)) {  // a goal has no edges
              const State* s = nullptr;
              if constexpr (kDecodes) {
                machine.decode(seen.bytesOf(id), sc.state);
                s = &sc.state;
              } else {
                s = &frontier[id - levelBegin];
              }
              for (std::size_t r = 0; r < robots; ++r) {
                sc.out.clear();
                // Labels are for traces, which replaySteps rebuilds: skip them when the machine
                // can.
                if constexpr (requires { machine.successors(*s, r, sc.out, false); })
                  machine.successors(*s, r, sc.out, false);
                else
                  machine.successors(*s, r, sc.out);
                for (std::size_t k = 0; k < sc.out.size(); ++k) {
                  const auto offset = static_cast<std::uint32_t>(ch.bytes.size());
                  machine.encode(sc.out[k].state, ch.bytes);
                  const auto length = static_cast<std::uint32_t>(ch.bytes.size() - offset);
                  bool joined = false, orElse = false;
                  if constexpr (kJoins) joined = k != 0 && sc.out[k].joined;
                  if constexpr (kOffers) orElse = k != 0 && sc.out[k].orElse;
                  ch.successors.push_back(
                      {ByteStateSet::hashOf(Bytes(ch.bytes.data() + offset, length)), offset,
                       length, static_cast<std::uint32_t>(r << 24 | k), joined, orElse});
                  if constexpr (!kDecodes) ch.states.push_back(std::move(sc.out[k].state));
                }
              }
            }
            ch.ends.push_back(static_cast<std::uint32_t>(ch.successors.size()));
          }
          ch.done = true;
        }
      });

      const std::uint32_t fresh = static_cast<std::uint32_t>(g.size());
      for (Chunk& ch : chunks) {
        if (!ch.done) {  // a limit stopped phase A before this chunk
          stop = true;
          break;
        }
        std::uint32_t begin = 0;
        for (std::uint32_t i = 0; i < ch.count && !stop; ++i) {
          const std::uint32_t id = ch.first + i;
          const std::uint32_t end = ch.ends[i];
          if (g.complete(id)) {
            g.edgeBegin.push_back(g.edges.size());
            continue;
          }
          const std::size_t edgesBefore = g.edges.size();
          for (std::uint32_t k = begin; k < end; ++k) {
            const Pending& p = ch.successors[k];
            const Bytes b(ch.bytes.data() + p.offset, p.length);
            // Only a new state would exceed the limit; an edge to a known one is fine.
            if (options.maxStates > 0 && g.size() >= options.maxStates &&
                !seen.find(b, p.hash)) {
              g.edges.resize(edgesBefore);  // this state stays unexpanded
              if constexpr (kJoins) g.joined.resize(edgesBefore);
              if constexpr (kOffers) g.orElse.resize(edgesBefore);
              stopWith(verifier::Limit::States);
              stop = true;
              break;
            }
            const auto [to, isNew] = seen.insert(b, p.hash);
            if (isNew) {
              record(id, p.via, depth + 1);
              if constexpr (!kDecodes) nextFrontier.push_back(std::move(ch.states[k]));
            }
            g.edges.push_back(to);
            if constexpr (kJoins) g.joined.push_back(p.joined);
            if constexpr (kOffers) g.orElse.push_back(p.orElse);
          }
          if (stop) break;
          result.transitions += end - begin;
          g.flags[id] |= InterleavingGraph::kExpanded |
                         (end == begin ? InterleavingGraph::kTerminal : 0);
          g.edgeBegin.push_back(g.edges.size());
          begin = end;
        }
        if (stop) break;
      }
      chunks.clear();
      chunks.shrink_to_fit();

      const std::uint32_t freshEnd = static_cast<std::uint32_t>(g.size());
      std::atomic<std::uint32_t> nextNew{fresh};
      team.run([&](unsigned t) {
        Scratch& sc = scratch[t];
        for (;;) {
          const std::uint32_t a = nextNew.fetch_add(256, std::memory_order_relaxed);
          if (a >= freshEnd) return;
          for (std::uint32_t id = a; id < std::min(freshEnd, a + 256); ++id) {
            if constexpr (kDecodes) {
              machine.decode(seen.bytesOf(id), sc.state);
              classify(id, sc.state);
            } else {
              classify(id, nextFrontier[id - levelEnd]);
            }
          }
        }
      });
      sliceBegin = sliceEnd;
    }
    levelBegin = levelEnd;
    levelEnd = static_cast<std::uint32_t>(g.size());
    ++depth;
    if constexpr (!kDecodes) {
      frontier.swap(nextFrontier);
      nextFrontier.clear();
    }
  }
  result.limit = static_cast<verifier::Limit>(stoppedBy.load());
  result.depth = g.depthStates.empty() ? 0 : g.depthStates.size() - 1;
  result.storedStateBytes = seen.storedBytes();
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
