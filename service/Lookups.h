#pragma once
// Rule sets, robot algorithms, robot models and collision semantics by the names a user gives
// (--rules, --variant, --algorithm, --robot, --collisions, --ties): an unknown name is an
// InputError of its option listing what is known.

#include <memory>
#include <string>
#include <vector>

#include "geometry/ShapeMap.h"
#include "planner/RobotAlgorithms.h"
#include "planner/RobotModel.h"
#include "planner/Simulator.h"
#include "verifier/RuleSet.h"

namespace cairn::service {

// The rule set named by --rules, with --variant checked against it (alg1 only: 1A, 1B, 1C);
// unknown names and misplaced variants are InputErrors listing what is known.
const verifier::RuleSetInfo& ruleSetByName(const std::string& name, const std::string& variant);

// The variant in force for `info` (its default when none was given), or "" for a rule set
// without variants.
std::string variantInForce(const verifier::RuleSetInfo& info, const std::string& variant);

// Builds `info` for `design`; a design the rule set cannot take (e.g. 1A without marker-edge, or
// too large) is an InputError of `file`.
std::unique_ptr<verifier::RuleSet> makeRuleSet(const verifier::RuleSetInfo& info,
                                               const geometry::ShapeMap& design,
                                               const std::string& file, const std::string& variant);

// The robot model of --robot: a JSON file (planner/RobotModel.h), or the paper's ER1 for "" and
// "default".
planner::RobotModel robotModel(const std::string& option);

// The robot algorithm named by --algorithm (planner/RobotAlgorithms.h); an InputError of
// --algorithm listing the known names otherwise.
const planner::RobotAlgorithmInfo& robotAlgorithmByName(const std::string& name);

// The collision semantics of --collisions share|wait (empty: the algorithm's default),
// --drop-on-robot and --ties lowest-id|first (empty: lowest-id); any other --collisions or
// --ties is an InputError.
planner::CollisionSemantics collisionsFor(const planner::RobotAlgorithmInfo& algorithm,
                                          const std::string& collisions, bool dropOnRobot,
                                          const std::string& ties = "");
inline const std::vector<std::string> kCollisionNames = {"share", "wait"};
inline const std::vector<std::string> kTieNames = {"lowest-id", "first"};

}  // namespace cairn::service
