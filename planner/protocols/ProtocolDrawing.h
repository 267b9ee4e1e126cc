#pragma once
// Optional part of a robot protocol (planner/protocols/RobotProtocol.h): what the protocol adds
// to a picture of the swarm (planner/SwarmView.h) beyond the blocks and robots the core draws.
// A protocol without one draws nothing of its own (RobotProtocol::drawing() is nullptr).
//
// Thread safety: as RobotProtocol, every const member function may be called concurrently.

#include "planner/Swarm.h"
#include "planner/SwarmView.h"

namespace cairn::planner {

class ProtocolDrawing {
 public:
  virtual ~ProtocolDrawing() = default;
  // Adds the protocol's part of `s` to `view`, whose blocks and robots the core has set: the
  // face states of view.blocks, one entry per block (SwarmView::faces).
  virtual void drawFaces(const Swarm::State& s, SwarmView& view) const = 0;
};

}  // namespace cairn::planner
