#pragma once
// Plans one gripper drop: from a pose on the robot's perimeter route to a pose
// whose held block lies over the site within the magnets' capture tolerance, collision-free for
// the given partial structure. The implementation uses OMPL (SE(2) with Reeds-Shepp or Dubins
// curves, RRTConnect, simplification, dense re-check); this header does not include it.

#include <optional>
#include <string>
#include <vector>

#include "geometry/Cell.h"
#include "planner/Pose.h"
#include "planner/RobotModel.h"

namespace cairn::planner {

struct DropRequest {
  std::vector<geometry::Cell> placed;  // the partial structure's blocks
  geometry::Cell site;                 // where the block goes; \pre not in `placed`
  // Start pose; when absent, the valid pose nearest the site among the four poses on the
  // bounding box of placed ∪ {site} grown by `startClearance`, level with the site (south,
  // west, north, east of it), facing the structure.
  std::optional<Pose> start;
  double startClearance = 2.0;
  // The state space's x/y bounds: the bounding box grown by this much (must exceed
  // startClearance plus the robot's reach).
  double boundsMargin = 4.5;
  // Bounds the whole call; exceeded -> NoApproach. Only this limit depends on the machine:
  // within it, the restarts (fixed iteration counts) and their seeds decide the outcome.
  double timeBudgetSeconds = 1.0;
  unsigned seed = 1;                // all sampling derives from it: equal requests, equal paths
  double recheckResolution = 0.01;  // dense re-check spacing along the path, in blocks
  // Planning grows the robot's shapes by this much (blocks) and checks motions densely enough
  // that the exact shapes cannot touch a block between checked states (DropPlanner.cpp).
  // Drop poses therefore need this much clearance too. 0.02 blocks = 0.17 in.
  double planningMargin = 0.02;
};

enum class DropFailure {
  None,
  // No sampled drop pose is valid: the site cannot be reached by any pose within the capture
  // tolerance (in planar mode e.g. the held block overlaps placed blocks at every such pose).
  NoClearance,
  NoStart,        // the start pose collides and no default start pose is free
  NoApproach,     // drop poses exist but no collision-free path was found within the time budget
  RecheckFailed,  // a path was found but the dense re-check after simplification rejected it
};

std::string toString(DropFailure f);  // "none", "no-clearance", "no-start", "no-approach", ...

struct DropResult {
  bool ok = false;
  DropFailure failure = DropFailure::None;
  std::string reason;               // empty when ok; a sentence a person can act on otherwise
  double pathLength = 0;            // along the turning model's curves, in blocks
  double planningSeconds = 0;       // wall time of the whole call (informative only)
  std::vector<Pose> waypoints;      // the simplified path, start first, drop pose last
  bool denseRecheckPassed = false;  // every state at recheckResolution spacing is valid
  std::size_t recheckedStates = 0;
  int validDropPoses = 0;  // of the sampled drop poses, how many were valid
  int attempts = 0;        // RRTConnect restarts used (a fixed iteration count each)
};

// Samples the path through `waypoints` along the robot's Reeds-Shepp or Dubins curves, at most
// `spacing` blocks apart, first and last waypoint included (to draw a drop path as the robot
// drives it: straight lines between waypoints would cut through blocks).
std::vector<Pose> samplePath(const RobotModel& robot, const std::vector<Pose>& waypoints,
                             double spacing = 0.05);

class DropPlanner {
 public:
  explicit DropPlanner(RobotModel model) : model_(model) {}
  const RobotModel& model() const { return model_; }
  // Thread-safe: every call builds its own OMPL problem. Throws std::invalid_argument when the
  // site already holds a block (a caller's bug, not bad input).
  DropResult plan(const DropRequest& request) const;

 private:
  RobotModel model_;
};

}  // namespace cairn::planner
