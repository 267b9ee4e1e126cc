// The registry of built-in rule sets (verifier/RuleSet.h): adding one is one line here.

#include <algorithm>
#include <stdexcept>
#include <string>

#include "verifier/RuleSet.h"
#include "verifier/rules/Adjacent.h"
#include "verifier/rules/Alg1.h"
#include "verifier/rules/Alg2.h"
#include "verifier/rules/Alg2Fixed.h"
#include "verifier/rules/Physical.h"
#include "verifier/rules/Row.h"

namespace cairn::verifier {

const std::vector<RuleSetInfo>& ruleSets() {
  static const std::vector<RuleSetInfo> all = {
      adjacentRuleSet(), physicalRuleSet(), rowRuleSet(), alg2RuleSet(), alg2FixedRuleSet(),
      alg1RuleSet(),
  };
  return all;
}

const RuleSetInfo* findRuleSet(std::string_view name) {
  const auto& all = ruleSets();
  const auto it =
      std::find_if(all.begin(), all.end(), [&](const RuleSetInfo& r) { return r.name == name; });
  return it == all.end() ? nullptr : &*it;
}

const RuleSetInfo& ruleSetNamed(std::string_view name) {
  if (const RuleSetInfo* r = findRuleSet(name)) return *r;
  std::string known;
  for (const RuleSetInfo& r : ruleSets()) known += (known.empty() ? "" : ", ") + r.name;
  throw std::invalid_argument("unknown rule set '" + std::string(name) +
                              "'; the rule sets are: " + known);
}

}  // namespace cairn::verifier
