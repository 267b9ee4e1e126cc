#include "verifier/Alg1Step.h"

namespace cairn::verifier {

std::string toString(const Alg1Robot& robot) {
  return geometry::toString(robot.pose) + (robot.seenRowStart ? ", seen-row-start" : "");
}

}  // namespace cairn::verifier
