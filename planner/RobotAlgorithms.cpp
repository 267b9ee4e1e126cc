#include "planner/RobotAlgorithms.h"

#include <deque>
#include <stdexcept>

#include "planner/protocols/Alg1Protocol.h"
#include "planner/protocols/Alg2Protocol.h"
#include "verifier/RuleSet.h"

namespace cairn::planner {
namespace {

// A deque, so that the references handed out stay valid when an algorithm is registered later.
std::deque<RobotAlgorithmInfo>& registry() {
  static std::deque<RobotAlgorithmInfo> algorithms{
      alg1MarkerEdgeAlgorithm(),
      alg1LabelsAlgorithm(),
      alg1CoordinatesAlgorithm(),
      alg2Algorithm(),
  };
  return algorithms;
}

}  // namespace

const RobotProtocolVariant* RobotAlgorithmInfo::protocolVariant(bool literal) const {
  if (protocols.empty()) return nullptr;
  return literal && protocols.size() > 1 ? &protocols[1] : &protocols[0];
}

std::string RobotAlgorithmInfo::protocolFor(bool literal) const {
  const RobotProtocolVariant* v = protocolVariant(literal);
  return v == nullptr ? std::string() : v->ruleSet->name;
}

const std::deque<RobotAlgorithmInfo>& robotAlgorithms() { return registry(); }

const RobotAlgorithmInfo* findRobotAlgorithm(std::string_view name) {
  for (const RobotAlgorithmInfo& info : registry())
    if (info.name == name) return &info;
  return nullptr;
}

const RobotAlgorithmInfo& robotAlgorithm(geometry::Algorithm a) {
  for (const RobotAlgorithmInfo& info : registry())
    if (info.paper && info.markerRules == a) return info;
  throw std::logic_error("no robot algorithm for " + std::string(geometry::toString(a)));
}

std::vector<std::string> robotAlgorithmList(bool paperOnly) {
  std::vector<std::string> names;
  for (const RobotAlgorithmInfo& info : registry())
    if (info.paper || !paperOnly) names.push_back(info.name);
  return names;
}

std::string robotAlgorithmNames(bool paperOnly) {
  return verifier::alternatives(robotAlgorithmList(paperOnly));
}

void registerRobotAlgorithm(RobotAlgorithmInfo info) {
  if (findRobotAlgorithm(info.name))
    throw std::invalid_argument("robot algorithm " + info.name + " is registered twice");
  registry().push_back(std::move(info));
}

}  // namespace cairn::planner
