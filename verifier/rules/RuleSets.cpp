// The registry of built-in rule sets (verifier/RuleSet.h): adding one is one line here.

#include <algorithm>
#include <deque>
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

namespace {

// Test rule sets (addTestRuleSet): a deque, so that references stay valid as it grows.
std::deque<RuleSetInfo>& testRuleSets() {
  static std::deque<RuleSetInfo> extra;
  return extra;
}

}  // namespace

const RuleSetInfo& addTestRuleSet(RuleSetInfo info) {
  if (findRuleSet(info.name) != nullptr)
    throw std::invalid_argument("addTestRuleSet: the name '" + info.name + "' is taken");
  return testRuleSets().emplace_back(std::move(info));
}

std::vector<const RuleSetInfo*> allRuleSets() {
  std::vector<const RuleSetInfo*> out;
  for (const RuleSetInfo& r : ruleSets()) out.push_back(&r);
  for (const RuleSetInfo& r : testRuleSets()) out.push_back(&r);
  return out;
}

const RuleSetInfo* findRuleSet(std::string_view name) {
  for (const RuleSetInfo* r : allRuleSets())
    if (r->name == name) return r;
  return nullptr;
}

const RuleSetVariant* RuleSetInfo::findVariant(std::string_view variantName) const {
  if (variantName.empty()) variantName = defaultVariant;
  const auto it = std::find(variants.begin(), variants.end(), variantName);
  return it == variants.end() ? nullptr : &*it;
}

std::vector<std::string> RuleSetInfo::variantNames() const {
  std::vector<std::string> names;
  for (const RuleSetVariant& v : variants) names.push_back(v.name);
  return names;
}

std::vector<geometry::Symmetry> identitySymmetry() { return {geometry::Symmetry()}; }

std::vector<geometry::Symmetry> rotationSymmetries() {
  std::vector<geometry::Symmetry> group;
  for (geometry::Symmetry s : geometry::kSymmetries)
    if (s.isRotation()) group.push_back(s);
  return group;
}

std::vector<geometry::Symmetry> allSymmetries() {
  return {geometry::kSymmetries.begin(), geometry::kSymmetries.end()};
}

std::string alternatives(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

std::string alternatives(const std::vector<RuleSetVariant>& variants) {
  std::vector<std::string> names;
  for (const RuleSetVariant& v : variants) names.push_back(v.name);
  return alternatives(names);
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
