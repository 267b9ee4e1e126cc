#pragma once
// What one robot algorithm adds to the shared swarm core (planner/Swarm.h): the core stepping
// interface. The core owns locomotion (perimeter moves, the wait semantics of collisions,
// miscount slips), arrivals, attachment (who may drop on a shared site, misplaced blocks, robots
// backing off), fault injection and the counters; a protocol owns how a robot at the structure
// establishes its position, when it attaches, and the protocol state it keeps (RobotState::flags
// and the two stores of Swarm::State, `blockState` and `robotMemory`, all opaque to the core).
//
// Beyond stepping, a protocol may offer optional parts, one interface each, reached through the
// accessors below (nullptr when the protocol has none):
// - ProtocolStateCoding (ProtocolStateCoding.h): how its stores are stored, canonicalised and
//   ordered by the robot-level search; needed as soon as it fills a store;
// - ProtocolDrawing (ProtocolDrawing.h): what it adds to a picture;
// - ProtocolSymmetry (ProtocolSymmetry.h): whether robot ids play a part in it;
// - ProtocolMemory (ProtocolMemory.h): the memory abstraction.
// A protocol implements an interface by deriving from it and returning `this`.
//
// Each protocol lives in its own file in planner/protocols/ and is listed once in
// planner/RobotAlgorithms.cpp (one defined elsewhere joins with registerRobotAlgorithm).
//
// Thread safety: a protocol is immutable after construction; every const member function may be
// called concurrently (the robot-level verifier expands states from several threads).

#include <cstddef>
#include <cstdlib>
#include <optional>
#include <string>

#include "geometry/Cell.h"
#include "planner/Swarm.h"
#include "planner/protocols/ProtocolDrawing.h"
#include "planner/protocols/ProtocolMemory.h"
#include "planner/protocols/ProtocolStateCoding.h"
#include "planner/protocols/ProtocolSymmetry.h"
#include "planner/protocols/RobotStep.h"
#include "verifier/PartialStructure.h"

namespace cairn::planner {

class RobotProtocol {
 public:
  virtual ~RobotProtocol() = default;

  // The protocol of Alg 2 (`alg2-fixed` or `alg2`); "" when there is no choice of protocol.
  virtual std::string protocolName() const { return {}; }
  // The rule set that answers which sites are attachable, as a dead end's reason names it.
  virtual std::string ruleSetName() const = 0;
  // The suffix of the robot-level rules name, "robots:" + this: "1A", "2", "2-literal".
  virtual std::string rulesName() const = 0;

  // Fills the protocol's part of the initial state (its stores `blockState` and `robotMemory`); the core
  // has set the marker and the robots (flags 0).
  virtual void initialize(Swarm::State&) const {}
  // Whether a robot arriving at the structure must first establish its position (Locating).
  virtual bool locatesOnArrival() const { return false; }
  // Robot r starts a new walk (it arrived, or backed off to the cache): forget what the last walk
  // learnt.
  virtual void startWalk(Swarm::State&, std::size_t /*r*/) const {}

  // A Locating robot's step: returns true or false when the step is decided (acted, cannot act),
  // or nullopt when the robot now knows its position (the protocol set it Seeking and
  // step.locatedNow) and goes on to seek() in the same step.
  virtual std::optional<bool> locate(RobotStep&) const { return std::nullopt; }
  // Whether Locating robot q establishes its position on its next step.
  virtual bool locatesNext(const Swarm::State&, std::size_t /*q*/) const { return false; }
  // A Seeking robot's step: decide whether to attach at step.site (then step.attach()), or walk.
  virtual bool seek(RobotStep&) const = 0;
  // Whether robot q, standing on `site` and believing itself at site + error, would attach there
  // on its next step (robots sharing a site they all want: the lowest id attaches).
  virtual bool wantsSite(const Swarm::State&, std::size_t q, geometry::Cell site,
                         geometry::Cell error) const = 0;
  // Called by RobotStep::attach for a design site, before its bit is set (Alg 2: face states).
  virtual void attached(Swarm::State&, verifier::CellSetView /*before*/,
                        std::size_t /*site*/) const {}

  // The sites where attachment is permitted now, as the Fig. 7 right panel counts them.
  virtual std::size_t permittedSites(const Swarm::State&) const = 0;
  // Whether any design site can still be attached (false: a dead end). \pre not complete
  virtual bool anySitePermitted(const Swarm::State&) const = 0;

  // Whether the next step of robot r in `s` may read robot q (q != r) at all: its phase, pose or
  // flags. The abstraction for any number of robots (planner/AnyRobotsSearch.h) computes a
  // robot's steps beside every companion this admits, so it must hold every robot a step can
  // read. The core reads the robots on r's site (who may attach) and on the site of r's next
  // move (wait semantics); an arrival reads every robot at the structure, but only to refuse
  // poses. The default admits every robot at the structure within one cell of r (either axis);
  // a protocol that reads further must say so.
  virtual bool mayReadRobot(const Swarm::State& s, std::size_t r, std::size_t q) const {
    const RobotState& a = s.robots[r];
    const RobotState& b = s.robots[q];
    return b.atStructure() && std::abs(a.x - b.x) <= 1 && std::abs(a.y - b.y) <= 1;
  }

  // The optional parts (see the top of this file); nullptr when absent.
  virtual const ProtocolStateCoding* stateCoding() const { return nullptr; }
  virtual const ProtocolDrawing* drawing() const { return nullptr; }
  virtual const ProtocolSymmetry* symmetry() const { return nullptr; }
  virtual const ProtocolMemory* memory() const { return nullptr; }
};

}  // namespace cairn::planner
