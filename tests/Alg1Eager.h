#pragma once
// "1C-eager", a test-only robot algorithm: Alg 1C without the row-start condition (line 9 of
// Alg 1 attaches at the end of a row whether or not the robot has passed the start of one).
// Each test binary that runs it registers it (planner::registerRobotAlgorithm).

#include <memory>

#include "planner/RobotAlgorithms.h"
#include "planner/protocols/Alg1Protocol.h"

namespace cairn::test {

class Alg1Eager final : public planner::Alg1Protocol {
 public:
  explicit Alg1Eager(const planner::Swarm& swarm) : Alg1Protocol(swarm, "1C-eager") {}

  verifier::Alg1Step decide(const verifier::Alg1Robot& belief,
                            const planner::BeliefWorld& world) const override {
    // The paper's rule, with seen-row-start taken as always true.
    return verifier::alg1Step({belief.pose, true}, world);
  }

 protected:
  bool readsPosition(const planner::RobotStep&) const override { return true; }  // as 1C
};

inline planner::RobotAlgorithmInfo eagerAlgorithm() {
  planner::RobotAlgorithmInfo info;
  info.name = "1C-eager";
  info.description = "Alg 1C attaching at every end of a row (tests only)";
  info.source = "tests/Alg1Eager.h";
  info.markerRules = geometry::Algorithm::A1C;
  info.make = [](const planner::Swarm& swarm) -> std::unique_ptr<planner::RobotProtocol> {
    return std::make_unique<Alg1Eager>(swarm);
  };
  return info;
}

}  // namespace cairn::test
