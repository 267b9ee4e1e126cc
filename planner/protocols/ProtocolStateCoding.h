#pragma once
// Optional part of a robot protocol (planner/protocols/RobotProtocol.h): how the protocol's own
// part of Swarm::State is stored by the robot-level search (planner/RobotSearchParts.h,
// StoredSwarm), canonicalised and ordered. That part is opaque to the core and to the search:
//
// - RobotState::flags, kRobotFlagBits bits per robot, which the core clears on arrival and the
//   search stores and orders as they are (no coding needed);
// - Swarm::State::blockState, bytes about the world (per block, or shared by all robots);
// - Swarm::State::robotMemory, words of per-robot memory.
//
// The core copies and compares both stores and never reads them. A protocol that fills either
// one (in RobotProtocol::initialize) must give this coding; one that keeps both empty needs
// none (RobotProtocol::stateCoding() is nullptr: Swarm::stateCoding() then gives
// noProtocolStateCoding(), and a Swarm refuses to be built for a protocol that fills a store
// without a coding).
//
// Contract: for every state s the search stores (canonicalised when it reduces), decoding what
// encode wrote gives s's stores back exactly, and states with different stores write different
// bits; compact and wide are the search's two forms (planner/RobotSearchParts.h): fitsCompact
// says whether the compact widths hold s, and the wide form must hold every state.
//
// Thread safety: as RobotProtocol, every const member function may be called concurrently.

#include <algorithm>
#include <cstddef>

#include "planner/BitCoding.h"
#include "planner/Swarm.h"

namespace cairn::planner {

// The bits a stored cell set (one bit per design cell) keeps of its word `word` when compact:
// the design's cells in it; 64 when wide.
inline unsigned cellSetWordBits(std::size_t cells, std::size_t word, bool compact) {
  if (!compact) return 64;
  const std::size_t below = 64 * word;
  return below >= cells ? 0 : static_cast<unsigned>(std::min<std::size_t>(64, cells - below));
}

class ProtocolStateCoding {
 public:
  virtual ~ProtocolStateCoding() = default;

  // Zeroes what of robot r's protocol state no future step reads once r is Away or Lost, so the
  // robot-level search merges states that differ only there (Swarm::canonicalize calls it; the
  // core has already cleared r's flags).
  virtual void canonicalize(Swarm::State& /*s*/, std::size_t /*r*/) const {}

  // Whether the stores of `s` fit the compact widths.
  virtual bool fitsCompact(const Swarm::State& s) const = 0;
  // Writes `blockState` (written after the structure, before the robots).
  virtual void encodeShared(const Swarm::State& s, BitWriter& out, bool compact) const = 0;
  // Reads `blockState` back, and sizes `robotMemory` for s.robots.size() robots (decodeRobot fills it).
  // \pre s.robots has its size
  virtual void decodeShared(BitReader& in, Swarm::State& s, bool compact) const = 0;
  // Writes robot r's part of `robotMemory` (written after the robot's core fields).
  virtual void encodeRobot(const Swarm::State& s, std::size_t r, BitWriter& out,
                           bool compact) const = 0;
  virtual void decodeRobot(BitReader& in, Swarm::State& s, std::size_t r, bool compact) const = 0;
  // A strict total order of robot a's and robot b's parts of `robotMemory` (equivalent exactly when
  // equal), which sorts robots whose core fields and flags are equal when the search merges
  // states equal up to a permutation of robot ids.
  virtual bool robotLess(const Swarm::State& s, std::size_t a, std::size_t b) const = 0;
};

// The coding of a protocol that keeps both stores empty: it writes nothing and reads nothing
// back, and throws std::logic_error when asked to write a state whose stores are not empty.
const ProtocolStateCoding& noProtocolStateCoding();

}  // namespace cairn::planner
