// Alg 1C: every block holds its coordinates, so a robot knows its position from the first block it
// touches and corrects a miscounted position at every step.

#include "planner/protocols/Alg1Protocol.h"

namespace cairn::planner {
namespace {

class Alg1Coordinates final : public Alg1Protocol {
 public:
  explicit Alg1Coordinates(const Swarm& swarm) : Alg1Protocol(swarm, "1C") {}

 protected:
  bool readsPosition(const RobotStep&) const override { return true; }
};

}  // namespace

RobotAlgorithmInfo alg1CoordinatesAlgorithm() {
  RobotAlgorithmInfo info;
  info.name = "1C";
  info.description = "Alg 1, every block holds its coordinates";
  info.source = "Section IV-C, Alg. 1 (1C)";
  info.markerRules = geometry::Algorithm::A1C;
  info.paper = true;
  info.livenessArgued = true;
  info.make = [](const Swarm& swarm) -> std::unique_ptr<RobotProtocol> {
    return std::make_unique<Alg1Coordinates>(swarm);
  };
  return info;
}

}  // namespace cairn::planner
