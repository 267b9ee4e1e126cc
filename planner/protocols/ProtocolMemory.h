#pragma once
// Optional part of a robot protocol (planner/protocols/RobotProtocol.h): the memory abstraction
// (planner/MemoryAbstraction.h) for a protocol whose robots remember from one walk to the next
// (their memory kept in Swarm::State::robotMemory, and what they count while Locating). A protocol
// without one (RobotProtocol::memory() is nullptr) cannot be verified with its memory
// abstracted; the exact search is unaffected.
//
// Thread safety: as RobotProtocol, every const member function may be called concurrently.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "planner/Swarm.h"

namespace cairn::planner {

// One yes/no question a step may ask of a robot's memory.
struct MemoryQuestion {
  std::size_t robot;
  // Read also by a robot attaching on `robot`'s site (RobotStep::mayAttach asks whether a
  // Locating robot there establishes its position next); else only by `robot`'s own step.
  bool readOnSite = false;
  std::uint8_t kind = 0;  // the protocol's own tag: which of its questions this is
  const char* yes = "";  // what the answers mean, for a step's label: "knows the block on its left"
  const char* no = "";
};

class ProtocolMemory {
 public:
  virtual ~ProtocolMemory() = default;

  // An abstract state keeps of the memory only a summary that holds in every concrete state
  // it stands for (none by default: labels all zero).
  // Sets the summary of `after`, a step of robot `actor` from the abstract state `before`
  // (after's memory is that of the concrete state the step was taken from, stepped).
  virtual void summarizeMemory(const Swarm::State& /*before*/, std::size_t /*actor*/,
                               Swarm::State& after) const {
    std::fill(after.robotMemory.begin(), after.robotMemory.end(), 0);
  }
  // Appends the questions some robot's next step may ask of the memory and the summary does
  // not answer, in increasing robot order. Contract: the memory is read only as these yes/no
  // questions, so that a step's result, the memory itself aside, is decided by the abstract
  // state (its summary included) and their answers.
  virtual void memoryQuestions(const Swarm::State&, std::vector<MemoryQuestion>&) const {}
  // Replaces the summary in `s` by a memory that holds it, gives answer bit i to questions[i]
  // and holds what the memory of every reachable state holds.
  virtual void assumeMemory(Swarm::State&, const std::vector<MemoryQuestion>& /*questions*/,
                            std::uint32_t /*answers*/) const {}
  // The answers the memory of the concrete state `s` gives (bit i to questions[i]): the
  // oracle the tests hold the abstraction's steps against.
  virtual std::uint32_t memoryAnswers(const Swarm::State& /*s*/,
                                      const std::vector<MemoryQuestion>& /*questions*/) const {
    return 0;
  }
  // ProtocolSymmetry::robotIdsMatter when the robots' memories are forgotten: "" when, memory
  // aside, renumbering the robots maps every step to a step.
  virtual std::string robotIdsMatterWithoutMemory(const SwarmOptions& options) const = 0;
};

}  // namespace cairn::planner
