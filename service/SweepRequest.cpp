#include "service/SweepRequest.h"

#include <algorithm>
#include <stdexcept>

#include "geometry/InputError.h"
#include "geometry/Polyominoes.h"
#include "service/ExplicitVerify.h"
#include "service/NumberChecks.h"
#include "verifier/RuleSet.h"

namespace cairn::service {

SweepRequest sweepRequest(int minCells, int maxCells, const std::vector<std::string>& rules,
                          const std::string& variant, bool holes, unsigned threads,
                          double timeLimit) {
  if (maxCells < 1 || maxCells > geometry::kMaxPolyominoCells)
    throw InputError("--max-cells", 0, 0,
                     "expected 1 to " + std::to_string(geometry::kMaxPolyominoCells) + ", not " +
                         std::to_string(maxCells));
  if (minCells < 1 || minCells > maxCells)
    throw InputError("--min-cells", 0, 0,
                     "expected 1 to --max-cells (" + std::to_string(maxCells) + "), not " +
                         std::to_string(minCells));
  SweepRequest request;
  verifier::SweepOptions& options = request.options;
  std::vector<std::string>& labels = request.labels;
  options.minCells = minCells;
  options.maxCells = maxCells;
  options.holes = holes ? geometry::HoleClass::WithHoles : geometry::HoleClass::HoleFree;
  const verifier::RuleSetInfo* withVariants = nullptr;  // the first rule set that takes --variant
  for (const std::string& group : rules) {
    for (const std::string& token : splitList(group)) {
      if (token.empty()) continue;
      try {
        options.rules.push_back(verifier::parseSweepRules(token, variant));
      } catch (const std::invalid_argument& e) {
        throw InputError("--rules", 0, 0, e.what());
      }
      if (withVariants == nullptr && !options.rules.back().info->variants.empty())
        withVariants = options.rules.back().info;
      const std::string label = options.rules.back().label();
      if (std::find(labels.begin(), labels.end(), label) != labels.end())
        throw InputError("--rules", 0, 0, "names " + label + " twice");
      labels.push_back(label);
    }
  }
  if (options.rules.empty()) throw InputError("--rules", 0, 0, "names no rule set");
  if (!variant.empty() && withVariants == nullptr)
    throw InputError("--variant", 0, 0,
                     "applies to --rules " + verifier::ruleSetsWithVariants() + " only");
  if (!variant.empty() && withVariants->findVariant(variant) == nullptr)
    throw InputError("--variant", 0, 0,
                     "expected " + verifier::alternatives(withVariants->variants) + ", not '" +
                         variant + "'");
  options.threads = searchThreads(threads);
  options.timeLimitSeconds = timeLimit;

  return request;
}

}  // namespace cairn::service
