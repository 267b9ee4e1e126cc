#pragma once
// Robot-level verification with the robots' memory forgotten (`verify --robots K
// --abstract-memory`): a proof method for protocols whose robots remember what they saw (1B's
// label maps and walk maps), whose exact state spaces multiply with every combination of
// memories (planner/RobotVerifier.h explores them all).
//
// The abstraction keeps everything of a state but the memory (Swarm::State::robotMemory, and for 1B
// the Locating robots' move counts), of which it keeps only a summary that is true of every
// concrete state it stands for (for 1B on a design whose marker can be enclosed: which robot
// attached the last block, which it knows; and a lower bound on each Locating robot's slack
// before it is lost; ProtocolMemory::summarizeMemory). A step reads the memory only as yes/no
// questions (for 1B: does this Locating robot know the block on its left? has it walked a full
// tour?; ProtocolMemory::memoryQuestions). An adversary
// picks the answers, the scheduler a robot's step from a concrete state with those answers
// (ProtocolMemory::assumeMemory), whose result is summarized again (the game:
// detail::MemoryFreeSwarm). So every concrete path maps to an abstract one, and:
//
// - safety: if no abstract state has a misplaced block, a blocked or a trapped site, no
//   reachable concrete state has one;
// - dead ends: if from every abstract state the scheduler can force a complete state whatever
//   the adversary answers (planner/InterleavingSearch.h, canForceComplete), then from every
//   reachable concrete state a complete state is reachable: its memory answers the questions
//   one way, and the scheduler's move for those answers is a step of the concrete state.
//
// Both together are the robot-level `correct` (AG EF complete and the three safety
// properties). The converse does not hold: the adversary may answer in ways no real memory
// does (forget a block a robot has just passed), so an abstract state may be unsafe or lost
// where no concrete one is. Then the run is `incomplete` with limit `engine` (the method cannot
// decide), never `counterexample`; the exact search is the one that finds counterexamples.
//
// With `symmetry`, states equal up to a permutation of robot ids are one, when the robots are
// interchangeable once their memories are forgotten (ProtocolMemory::robotIdsMatterWithoutMemory;
// for 1B also under the lowest-id tie rule, which only decides who learns a label).

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "planner/InterleavingSearch.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"
#include "planner/protocols/RobotProtocol.h"

namespace cairn::planner {

// "" when the memory abstraction applies to `swarm`, else why not (its robots keep no memory,
// or there are more than it handles).
std::string memoryAbstractionObstacle(const Swarm& swarm);

// Verifies `swarm` on the abstraction: verdict `correct`, or `incomplete` (a limit; or limit
// Engine when the abstraction cannot decide: RobotVerification::abstraction says why). The
// counts are those of the abstract states (states, complete states), of the game graph's edges
// (transitions) and BFS depth; the game's answers are edges of the abstract states, not states
// (RobotMemoryAbstraction::sharedAnswers counts those of shared questions). `decomposed`: see
// detail::MemoryFreeSwarm (the same verdict either way). \pre memoryAbstractionObstacle(swarm)
// is ""
RobotVerification verifyRobotsWithoutMemory(const Swarm& swarm, const InterleavingOptions& options,
                                            bool symmetry = false, bool decomposed = true);

namespace detail {

// The abstraction as a machine for exploreInterleavings (exposed for the tests). Its states are
// the abstract states; the game is in the marks of their successors (InterleavingSearch.h,
// canForceComplete): the scheduler picks a group of robots, the adversary the answers to the
// group's questions (joined), the scheduler a step of one of the group's robots under them
// (orElse).

class MemoryFreeSwarm {
 public:
  struct State {
    Swarm::State swarm;  // memory reduced to the protocol's summary
    // Set by decode(): the robots are as stored, so successors() need not store and decode
    // the state again to name them as its answers do.
    bool decoded = false;
  };
  struct Successor {
    State state;
    std::string label;
    bool joined = false;  // the adversary chooses between it and the one before it
    bool orElse = false;  // for the same answers, the scheduler may take it or the one before
  };

  // The most questions a group's answers cover (2^12 answers).
  static constexpr std::size_t kMaxGroupQuestions = 12;

  // `decomposed`: let the scheduler pick a group of robots that share questions (a robot, in
  // the usual case) before the adversary answers that group's questions (an equivalent game
  // with fewer nodes); false always lets the adversary answer every question first.
  MemoryFreeSwarm(const Swarm& swarm, bool symmetric, bool decomposed = true);
  ~MemoryFreeSwarm();
  MemoryFreeSwarm(const MemoryFreeSwarm&) = delete;
  MemoryFreeSwarm& operator=(const MemoryFreeSwarm&) = delete;

  State initial() const;
  std::size_t robots() const;
  bool complete(const State& s) const;
  // The robots are grouped by the questions their steps read (those that share one are in one
  // group; with `decomposed` false, all robots are one group). A robot that reads none gives its
  // steps. The lowest robot of a group that reads questions gives the group's choice: for each
  // set of answers to the group's questions (the first of each joined to the one before), the
  // steps of the group's robots from the concrete state of those answers (each after the first
  // orElse), or the state itself where none can act (an answer never won through this choice).
  // Every call that gives a group of several robots adds its sets of answers to sharedAnswers().
  void successors(const State& s, std::size_t r, std::vector<Successor>& out,
                  bool withLabels = true) const;
  void encode(const State& s, std::vector<std::uint8_t>& out) const;
  void decode(std::span<const std::uint8_t> bytes, State& s) const;
  std::uint16_t orbit(std::span<const std::uint8_t> bytes) const;  // 1 unless symmetric
  // Robot r's steps from the concrete state of `answers` (bits of questions(s.swarm)), as the
  // game gives them.
  void stepsUnder(const State& s, std::uint32_t answers, std::size_t r,
                  std::vector<Successor>& out) const;
  // The sets of answers given so far to questions that several robots' steps share.
  std::uint64_t sharedAnswers() const { return sharedAnswers_.load(std::memory_order_relaxed); }

  // The questions asked in `s` (its robots as stored: sorted when symmetric).
  std::vector<MemoryQuestion> questions(const Swarm::State& s) const;
  // A state of the swarm with its memory forgotten (the initial state's abstract form).
  Swarm::State forget(Swarm::State s) const;
  // The abstract form of `after`, a step of robot `actor` from the abstract state `before`
  // (ProtocolMemory::summarizeMemory).
  Swarm::State summarize(const Swarm::State& before, std::size_t actor, Swarm::State after) const;

 private:
  struct Impl;
  // Fills this thread's record of `s` (its canonical form, questions and groups) unless it
  // holds it already.
  void prepare(const State& s) const;
  // Robot p's steps from the concrete state of `answers`, for the state prepare() was given.
  void stepsOf(std::size_t p, std::uint32_t answers, std::vector<Successor>& out,
               bool withLabels) const;
  // Per robot, the indices into `asked` of the questions its next step reads.
  std::vector<std::vector<std::size_t>> readsOf(const Swarm::State& s,
                                                const std::vector<MemoryQuestion>& asked) const;
  // Per robot, the lowest robot of its group: robots whose steps read a common question, and
  // transitively, are one group.
  static std::vector<std::size_t> groupsOf(const std::vector<std::vector<std::size_t>>& reads,
                                           std::size_t questions);
  static std::string answersText(const std::vector<MemoryQuestion>& asked,
                                 const std::vector<std::size_t>& which, std::uint32_t answers);

  const Swarm& swarm_;
  std::unique_ptr<Impl> impl_;
  bool decomposed_;
  std::uint64_t serial_ = 0;
  mutable std::atomic<std::uint64_t> sharedAnswers_{0};
};

}  // namespace detail
}  // namespace cairn::planner
