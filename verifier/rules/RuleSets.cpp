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

std::string alternatives(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

std::string ruleSetsWithVariants() {
  std::vector<std::string> names;
  for (const RuleSetInfo& r : ruleSets())
    if (!r.variants.empty()) names.push_back(r.name);
  return alternatives(names);
}

const RuleSetInfo& ruleSetNamed(std::string_view name) {
  if (const RuleSetInfo* r = findRuleSet(name)) return *r;
  std::string known;
  for (const RuleSetInfo& r : ruleSets()) known += (known.empty() ? "" : ", ") + r.name;
  throw std::invalid_argument("unknown rule set '" + std::string(name) +
                              "'; the rule sets are: " + known);
}

}  // namespace cairn::verifier
