#pragma once
// The robot algorithms the swarm core (planner/Swarm.h) can run, as the rule sets are listed in
// verifier/RuleSet.h: each declares its name, the marker rules its designs obey, its protocol
// variants, its collision defaults and its help text once, and every command (simulate, fig7,
// verify --robots) reads them from here. Adding an algorithm is one protocol file in
// planner/protocols/ and one entry in RobotAlgorithms.cpp; an algorithm defined outside planner/
// (the tests' own) joins with registerRobotAlgorithm.

#include <deque>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/Algorithm.h"
#include "planner/Simulator.h"
#include "verifier/RuleSet.h"

namespace cairn::planner {

class RobotProtocol;
class Swarm;

// One protocol a robot algorithm can run, named once: the rule set that answers its sites
// (verifier/RuleSet.h; its name is what simulate's and verify's "protocol" and a dead end's
// reason print) and the suffix of the robot-level rules name, "robots:" + `rules`.
struct RobotProtocolVariant {
  const verifier::RuleSetInfo* ruleSet = nullptr;  // e.g. alg2-fixed
  std::string rules;                               // e.g. "2"
};

struct RobotAlgorithmInfo {
  std::string name;         // as --algorithm takes it: "1A"
  std::string description;  // one line
  std::string source;       // where in the paper
  // Whose marker rules (SPEC §2, geometry::validate) a design for this algorithm must satisfy.
  geometry::Algorithm markerRules = geometry::Algorithm::A1B;
  bool paper = false;  // one of the paper's four, which Fig. 7 compares
  // docs/robots-any.md argues that any number of robots can still finish the design (the
  // paper's four: 1A, 1C and 2 by the lowest-id robot at the structure, 1B by the robot that
  // attached the last block); verify --robots any checks that part only then.
  bool livenessArgued = false;
  // The protocol variants, the default first (alg2-fixed), then the literal one that
  // --alg2-literal selects (alg2); empty when the algorithm has no choice of protocol.
  std::vector<RobotProtocolVariant> protocols;
  CollisionSemantics collisions;  // the default collision semantics
  // Builds the protocol for a swarm (its design, options and robots are set). Throws
  // std::invalid_argument when the design cannot be used (e.g. 1A without a marker-edge).
  std::unique_ptr<RobotProtocol> (*make)(const Swarm& swarm) = nullptr;

  // protocols[1] when `literal` and there is one, protocols[0], or nullptr.
  const RobotProtocolVariant* protocolVariant(bool literal) const;
  // The name of protocolVariant(literal)'s rule set, or "".
  std::string protocolFor(bool literal) const;
  bool hasLiteralProtocol() const { return protocols.size() > 1; }
};

// Every algorithm, the paper's four first in the order 1A, 1B, 1C, 2 (a deque: references to
// entries stay valid when one is registered).
const std::deque<RobotAlgorithmInfo>& robotAlgorithms();
// nullptr when unknown.
const RobotAlgorithmInfo* findRobotAlgorithm(std::string_view name);
// The paper's algorithm `a`.
const RobotAlgorithmInfo& robotAlgorithm(geometry::Algorithm a);
// The names, for messages and help: "1A, 1B, 1C or 2" (paperOnly: the paper's four).
std::string robotAlgorithmNames(bool paperOnly = false);
std::vector<std::string> robotAlgorithmList(bool paperOnly = false);
// Adds an algorithm defined outside planner/. Call before any swarm is built (e.g. from a
// static initialiser); throws std::invalid_argument when the name is taken.
void registerRobotAlgorithm(RobotAlgorithmInfo info);

}  // namespace cairn::planner
