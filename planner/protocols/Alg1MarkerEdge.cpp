// Alg 1A: a robot establishes its position by walking the perimeter to the marker-edge, the one
// face of the marker block that tells it its position and heading; from there it counts its moves.

#include "planner/protocols/Alg1Protocol.h"
#include "verifier/rules/Alg1.h"

namespace cairn::planner {
namespace {

using geometry::Cell;
using geometry::Pose;
using verifier::CellSetRef;
using verifier::CellSetView;
using verifier::Word;

class Alg1MarkerEdge final : public Alg1Protocol {
 public:
  explicit Alg1MarkerEdge(const Swarm& swarm)
      : Alg1Protocol(swarm, "1A"),
        atMarker_(verifier::alg1RuleSet().make(swarm.design(), "1A")) {  // throws without one
    const geometry::Direction edge = *swarm.design().markerEdge();
    markerEdgePose_ =
        Pose{geometry::neighbour({0, 0}, edge), geometry::rightOf(geometry::opposite(edge))};
  }

  bool locatesOnArrival() const override { return true; }

  std::optional<bool> locate(RobotStep& step) const override {
    RobotState& rb = step.robot;
    if (step.pose == markerEdgePose_) {
      rb.phase = RobotPhase::Seeking;  // it now knows its position and heading
      rb.dx = rb.dy = 0;
      return std::nullopt;
    }
    if (step.moveBlocked) return false;
    // No count of the moves: nothing a 1A robot does depends on one (the marker-edge faces out of
    // the design, so every tour passes it), and a count would only tell apart states that behave
    // alike.
    step.walk(false);
    step.say([&] { return "locating, " + step.walkText(); });
    return step.commit();
  }

  bool locatesNext(const Swarm::State& s, std::size_t q) const override {
    return s.robots[q].pose() == markerEdgePose_;
  }

  // The site of a robot entering at the marker edge plus those the Seeking robots are heading
  // for.
  std::size_t permittedSites(const Swarm::State& s) const override {
    std::vector<Word> mask(swarm_.words(), 0);
    atMarker_->attachable(CellSetView{s.structure}, {}, CellSetRef{mask});
    // Plus the site each Seeking robot that counts right would attach at from where it is. The
    // true world, misplaced blocks included: a robot's pose is a perimeter pose of it.
    const BeliefWorld world{swarm_, s, {0, 0}};
    const CellSetRef sites{mask};
    for (const RobotState& o : s.robots) {
      if (o.phase != RobotPhase::Seeking || o.dx != 0 || o.dy != 0) continue;
      const verifier::Alg1Run run = verifier::runAlg1({o.pose(), seenRowStart(o)}, world);
      if (run.attachedAt) {
        const int i = swarm_.design().indexOf(run.attachedAt->site);
        if (i >= 0) sites.set(static_cast<std::size_t>(i));
      }
    }
    return CellSetView{mask}.count();
  }

 private:
  std::unique_ptr<verifier::RuleSet> atMarker_;  // alg1 rule set, variant 1A
  Pose markerEdgePose_;  // where position is established
};

}  // namespace

RobotAlgorithmInfo alg1MarkerEdgeAlgorithm() {
  RobotAlgorithmInfo info;
  info.name = "1A";
  info.description = "Alg 1, robots establish their position at the marker-edge";
  info.source = "Section IV-A, Alg. 1 (1A)";
  info.markerRules = geometry::Algorithm::A1A;
  info.paper = true;
  info.livenessArgued = true;
  info.make = [](const Swarm& swarm) -> std::unique_ptr<RobotProtocol> {
    return std::make_unique<Alg1MarkerEdge>(swarm);
  };
  return info;
}

}  // namespace cairn::planner
