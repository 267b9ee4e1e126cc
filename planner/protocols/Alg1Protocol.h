#pragma once
// Alg 1 (inert blocks) as a robot protocol: a Seeking robot runs lines 5-13 of the paper's
// algorithm (verifier::alg1Step) in its believed frame. The three variants differ in how a robot
// knows where it is (Section IV-A): 1A establishes its position at the marker-edge
// (Alg1MarkerEdge.cpp), 1B from a block whose label it knows (Alg1Labels.cpp), 1C from any block,
// since every block holds its coordinates (Alg1Coordinates.cpp).

#include <memory>

#include "geometry/Cell.h"
#include "planner/RobotAlgorithms.h"
#include "planner/protocols/RobotProtocol.h"
#include "verifier/Alg1Step.h"
#include "verifier/RuleSet.h"

namespace cairn::planner {

// Alg 1's one protocol flag (RobotState::flags bit 0): the robot has passed the start of a row
// (lines 5 and 13).
constexpr std::uint8_t kSeenRowStartFlag = 1;
inline bool seenRowStart(const RobotState& o) { return (o.flags & kSeenRowStartFlag) != 0; }
inline void setSeenRowStart(RobotState& o, bool seen) {
  o.flags =
      static_cast<std::uint8_t>(seen ? o.flags | kSeenRowStartFlag : o.flags & ~kSeenRowStartFlag);
}

// The world a robot running Alg 1 sees, in its believed frame: occupancy is sensed (the true cell
// is the believed one minus the robot's error), the design is read at the believed cell.
struct BeliefWorld {
  const Swarm& swarm;
  const Swarm::State& state;
  geometry::Cell error;  // believed - true

  bool occupied(geometry::Cell believed) const { return swarm.occupied(state, believed - error); }
  bool inDesign(geometry::Cell believed) const { return swarm.design().contains(believed); }
};

class Alg1Protocol : public RobotProtocol, public ProtocolSymmetry {
 public:
  // `name` is the variant ("1A", ...); the alg1 rule set with robots starting anywhere (1B) counts
  // the permitted sites unless a variant says otherwise.
  Alg1Protocol(const Swarm& swarm, std::string name);

  std::string ruleSetName() const override { return "alg1"; }
  std::string rulesName() const override { return name_; }
  bool seek(RobotStep& step) const override;
  bool wantsSite(const Swarm::State& s, std::size_t q, geometry::Cell site,
                 geometry::Cell error) const override;
  std::size_t permittedSites(const Swarm::State& s) const override;
  bool anySitePermitted(const Swarm::State& s) const override;
  // Without robot memory beyond a trip (1A, 1C), the winner of a shared site and the robots
  // that back off all end at the cache with nothing kept: ids decide nothing.
  std::string robotIdsMatter(const SwarmOptions&) const override { return {}; }
  const ProtocolSymmetry* symmetry() const override { return this; }

  // Lines 7-13 once, for a robot believing itself at belief.pose. Variants with another rule
  // override this; the default is the paper's (verifier::alg1Step).
  virtual verifier::Alg1Step decide(const verifier::Alg1Robot& belief,
                                    const BeliefWorld& world) const;

 protected:
  // Whether the robot reads its true position from the block on its left on this step (and so
  // corrects a miscounted belief).
  virtual bool readsPosition(const RobotStep&) const { return false; }
  // What the robot remembers of this step, on commit only (1B's labels). `attached` is whether it
  // attaches here.
  virtual void remember(RobotStep&, bool /*attached*/) const {}

  const Swarm& swarm_;
  std::string name_;
  std::unique_ptr<verifier::RuleSet> anywhere_;  // alg1 rule set, variant 1B
};

RobotAlgorithmInfo alg1MarkerEdgeAlgorithm();   // 1A
RobotAlgorithmInfo alg1LabelsAlgorithm();       // 1B
RobotAlgorithmInfo alg1CoordinatesAlgorithm();  // 1C

}  // namespace cairn::planner
