#pragma once
// One step of one robot at the structure, as the swarm core (planner/Swarm.h) prepares it for a
// protocol's locate() and seek() (planner/protocols/RobotProtocol.h).

#include <cstddef>
#include <string>

#include "geometry/Cell.h"
#include "geometry/Perimeter.h"
#include "planner/Swarm.h"

namespace cairn::planner {

// One step of one robot at the structure, as the core prepares it for a protocol: the robot's
// pose and its next perimeter move, and the actions a protocol may take. Everything is done on a
// copy of the robot (`robot`); the state is written only by commit(), so a step that returns
// false ("cannot act") leaves the state untouched.
class RobotStep {
 public:
  RobotStep(const Swarm& swarm, Swarm::State& state, std::size_t r, const Swarm::Choice& choice,
            std::string* label);

  const Swarm& swarm;
  Swarm::State& state;
  const std::size_t r;
  const Swarm::Choice& choice;
  RobotState robot;                    // the acting robot; written back by commit()
  SwarmCounters counted;               // what this step counts; added to the caller's by commit()
  const geometry::Pose pose;           // the robot's true pose
  const geometry::Cell site;           // pose.site
  const int siteIndex;                 // design index of `site`, -1 outside the design
  const int leftIndex;                 // design index of the cell on the robot's left, -1 outside
  const geometry::PerimeterMove move;  // the next perimeter move from `pose`
  const geometry::Pose movedTo;        // the pose after it
  const bool moveBlocked;  // wait semantics: the move would step onto another robot's site
  // The robot established its position on this very step (set by the protocol's locate()).
  bool locatedNow = false;

  // One perimeter step; the believed position slips by the choice's miscount when `slips`.
  void walk(bool slips);
  // The label of the step: robotName + " " + text(); text is called only when a label is wanted.
  template <class Text>
  void say(const Text& text) const {
    if (label_) *label_ = robotPrefix() + text();
  }
  bool labelled() const { return label_ != nullptr; }
  std::string walkText() const;  // "moves to (1, 0) facing north" / "turns right at ..."
  std::string siteText() const;  // toString(site)

  // Whether the robot may drop its block here now (collisions with robots standing on `site`).
  bool mayAttach() const;
  // Attaches at `site` (misplaced outside the design); robots standing here back off; the robot
  // goes Away. \pre mayAttach()
  void attach();
  // Writes the robot back and adds the counters. Returns true (the robot acted).
  bool commit();

 private:
  std::string robotPrefix() const;
  std::string* label_;
};

}  // namespace cairn::planner
