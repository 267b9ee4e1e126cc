#include "service/ExplicitVerify.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <thread>

#include "geometry/InputError.h"
#include "service/NumberChecks.h"
#include "verifier/BlockPool.h"
#include "verifier/DesignSymmetry.h"
#include "verifier/MemoryBudget.h"

namespace cairn::service {

std::uint64_t memoryLimit(const std::string& option) {
  if (!option.empty()) return parseByteSize("--max-memory", option);
  return verifier::defaultMemoryLimit();
}

std::uint64_t rankMemoryLimit(const std::string& option, unsigned ranksOnThisMachine) {
  const std::uint64_t limit = memoryLimit(option);
  return option.empty() && ranksOnThisMachine > 1 ? limit / ranksOnThisMachine : limit;
}

unsigned searchThreads(unsigned requested) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  return requested != 0 ? requested : std::min(2u, cores);
}

verifier::Verification exploreDesign(const geometry::ShapeMap& design,
                                     const verifier::RuleSet& rules,
                                     const verifier::RuleSetInfo& info, const std::string& variant,
                                     const verifier::SearchOptions& options,
                                     const std::string& file, bool symmetry,
                                     const std::string& where) {
  try {
    if (symmetry) {
      verifier::DesignSymmetry group;
      try {
        group = verifier::symmetryFor(design, info, variant, rules);
      } catch (const std::invalid_argument& e) {
        throw InputError("--symmetry", 0, 0, e.what());
      }
      if (group.order() == 1)
        std::fprintf(stderr,
                     "cairn verify: %s%s: the design has no symmetry about the marker that %s is "
                     "invariant under; --symmetry explores every state\n",
                     file.c_str(), where.c_str(), info.name.c_str());
      return verifier::exploreSymmetric(design, rules, info.name, options, group);
    }
    return verifier::explore(design, rules, info.name, options);
  } catch (const std::length_error& e) {
    throw InputError(file, 0, 0, e.what());
  }
}

std::vector<reports::MarkerRun> exploreAllMarkers(
    const geometry::ShapeMap& design, const verifier::RuleSetInfo& info, const std::string& variant,
    verifier::SearchOptions search, const std::string& file, bool symmetry,
    const std::function<void(geometry::Cell, verifier::SearchOptions&)>& beforeEach) {
  verifier::BlockPool pool;
  search.pool = &pool;
  const double timeLimit = search.timeLimitSeconds;
  const auto start = std::chrono::steady_clock::now();
  std::vector<reports::MarkerRun> runs;
  for (const geometry::Cell m : design.cells()) {
    reports::MarkerRun run{m, design.withMarkerAt(m), std::nullopt, {}};
    std::unique_ptr<verifier::RuleSet> rules;
    try {
      rules = info.make(run.design, variant);
    } catch (const std::invalid_argument& e) {
      run.skipped = e.what();
      runs.push_back(std::move(run));
      continue;
    }
    verifier::SearchOptions each = search;
    if (timeLimit > 0) {
      const double used =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      each.timeLimitSeconds = std::max(timeLimit - used, 1e-9);
    }
    if (beforeEach) beforeEach(m, each);
    run.result = exploreDesign(run.design, *rules, info, variant, each, file, symmetry,
                               " (marker " + geometry::toString(m) + ")");
    runs.push_back(std::move(run));
  }
  return runs;
}

}  // namespace cairn::service
