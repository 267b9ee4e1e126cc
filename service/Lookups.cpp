#include "service/Lookups.h"

#include <algorithm>
#include <stdexcept>

#include "geometry/InputError.h"
#include "service/BlockingIo.h"

namespace cairn::service {

const verifier::RuleSetInfo& ruleSetByName(const std::string& name, const std::string& variant) {
  const verifier::RuleSetInfo* info = nullptr;
  try {
    info = &verifier::ruleSetNamed(name);
  } catch (const std::invalid_argument& e) {
    throw InputError("--rules", 0, 0, e.what());
  }
  if (!variant.empty() && info->variants.empty())
    throw InputError("--variant", 0, 0,
                     "applies to --rules " + verifier::ruleSetsWithVariants() + " only, not to " +
                         info->name);
  if (!variant.empty() &&
      std::find(info->variants.begin(), info->variants.end(), variant) == info->variants.end())
    throw InputError("--variant", 0, 0,
                     "expected " + verifier::alternatives(info->variants) + ", not '" + variant +
                         "'");
  return *info;
}

std::string variantInForce(const verifier::RuleSetInfo& info, const std::string& variant) {
  if (info.variants.empty()) return "";
  return variant.empty() ? info.defaultVariant : variant;
}

std::unique_ptr<verifier::RuleSet> makeRuleSet(const verifier::RuleSetInfo& info,
                                               const geometry::ShapeMap& design,
                                               const std::string& file,
                                               const std::string& variant) {
  try {
    return info.make(design, variant);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, 0, 0, "rule set " + info.name + ": " + e.what());
  } catch (const std::length_error& e) {
    throw InputError(file, 0, 0, e.what());
  }
}

planner::RobotModel robotModel(const std::string& option) {
  if (option.empty() || option == "default") return planner::defaultRobotModel();
  // Read here rather than by planner::readRobotModel, so that a FIFO is waited for
  // interruptibly; a robot model is a few hundred bytes.
  return planner::parseRobotModel(readWholeFile(option, "the robot model", 1 << 20), option);
}

const planner::RobotAlgorithmInfo& robotAlgorithmByName(const std::string& name) {
  if (const planner::RobotAlgorithmInfo* info = planner::findRobotAlgorithm(name)) return *info;
  throw InputError("--algorithm", 0, 0,
                   "expected " + planner::robotAlgorithmNames() + ", not '" + name + "'");
}

planner::CollisionSemantics collisionsFor(const planner::RobotAlgorithmInfo& algorithm,
                                          const std::string& collisions, bool dropOnRobot,
                                          const std::string& ties) {
  planner::CollisionSemantics c = algorithm.collisions;
  if (collisions == "wait")
    c.shareSites = false;
  else if (collisions == "share")
    c.shareSites = true;
  else if (!collisions.empty())
    throw InputError("--collisions", 0, 0,
                     "expected " + verifier::alternatives(kCollisionNames) + ", not '" +
                         collisions + "'");
  c.dropOnRobot = c.dropOnRobot || dropOnRobot;
  if (ties == "first")
    c.firstWins = true;
  else if (!ties.empty() && ties != "lowest-id")
    throw InputError("--ties", 0, 0,
                     "expected " + verifier::alternatives(kTieNames) + ", not '" + ties + "'");
  return c;
}

}  // namespace cairn::service
