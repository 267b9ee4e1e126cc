#pragma once
// Optional part of a robot protocol (planner/protocols/RobotProtocol.h): whether robot ids play
// a part in it, which decides whether the robot-level search may merge states equal up to a
// permutation of robot ids (planner/RobotVerifier.h). A protocol without one is taken to let ids
// matter (RobotProtocol::symmetry() is nullptr; planner/RobotVerifier.cpp names the reason).
//
// Thread safety: as RobotProtocol, every const member function may be called concurrently.

#include <string>

#include "planner/Swarm.h"

namespace cairn::planner {

class ProtocolSymmetry {
 public:
  virtual ~ProtocolSymmetry() = default;
  // Why a robot's id can change what happens under `options`, "" when it cannot: then the
  // robots are interchangeable (renumbering them maps every step to a step), and the robot-level
  // search may merge states equal up to a permutation of robot ids. The core breaks one tie by
  // id (robots sharing a site they all want: the lowest attaches) unless
  // CollisionSemantics::firstWins; a protocol that answers "" under the lowest-id rule must make
  // the winner's and the losers' futures the same.
  virtual std::string robotIdsMatter(const SwarmOptions& options) const = 0;
};

}  // namespace cairn::planner
