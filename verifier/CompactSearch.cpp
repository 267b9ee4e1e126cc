#include "verifier/CompactSearch.h"

#include <algorithm>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

#include "verifier/CounterexampleOf.h"
#include "verifier/DesignMasks.h"
#include "verifier/SearchListener.h"
#include "verifier/StructureModel.h"
#include "verifier/search/KeyWidth.h"
#include "verifier/search/LimitGuard.h"
#include "verifier/search/WalkBack.h"

namespace cairn::verifier {
namespace {

template <std::size_t K>
Verification run(const geometry::ShapeMap& design, const DesignMasks& masks, const RuleSet& rules,
                 const SearchOptions& options) {
  using Model = StructureModel<K>;
  using Key = typename Model::Key;
  const Model model(masks, rules);
  const std::size_t w = model.structureWords();
  const auto keyLess = [](const Key& a, const Key& b) {
    for (std::size_t i = 0; i + 1 < K; ++i)
      if (a[i] != b[i]) return a[i] < b[i];
    return a[K - 1] < b[K - 1];
  };
  const auto keyEqual = [](const Key& a, const Key& b) {
    Word d = 0;
    for (std::size_t i = 0; i < K; ++i) d |= a[i] ^ b[i];
    return d == 0;
  };
  const auto structureLess = [w](const Key& a, const Key& b) {
    for (std::size_t i = 0; i < w; ++i)
      if (a[i] != b[i]) return a[i] < b[i];
    return false;
  };
  const auto sameStructure = [w](const Key& a, const Key& b) {
    for (std::size_t i = 0; i < w; ++i)
      if (a[i] != b[i]) return false;
    return true;
  };

  search::LimitGuard guard(options);
  Verification v;
  v.protocol = rules.protocolBytes() != 0;
  SearchStats& stats = v.stats;
  // Every layer, one after the other, in one buffer per thread (kept from call to call, so that
  // a sweep of many small designs allocates nothing here after the first); layer j is
  // keys[begin[j], begin[j + 1]).
  thread_local std::vector<Key> keys, next;
  keys.clear();
  keys.push_back(model.initial());
  std::vector<std::size_t> begin = {0, 1};
  const auto layerOf = [&](std::size_t j) {
    return std::span<const Key>(keys.data() + begin[j], begin[j + 1] - begin[j]);
  };
  std::uint64_t peakKeys = 1;
  if (options.listener) options.listener->start(1);
  std::vector<Key> path;
  for (std::size_t layer = 0;; ++layer) {
    const std::span<const Key> cur = layerOf(layer);
    std::uint64_t states = 0;
    for (std::size_t i = 0; i < cur.size(); ++i)
      if (i == 0 || !sameStructure(cur[i - 1], cur[i])) ++states;
    // The limits in the layered search's order: states, then the clock (an interruption
    // before the time limit), then memory (this driver's own keys, then the resident set).
    if (guard.overStates(stats.states + states)) {
      stats.limit = Limit::States;
    } else if (const Limit l = guard.clock(); l != Limit::None) {
      stats.limit = l;
    } else if (options.maxMemoryBytes != 0 &&
               (peakKeys * sizeof(Key) > options.maxMemoryBytes || guard.memoryNear())) {
      stats.limit = Limit::Memory;
    }
    if (stats.limit != Limit::None) {
      stats.limitLayer = layer;
      break;
    }
    guard.progress([&] {
      return SearchProgress{layer, stats.states, guard.elapsed(), peakKeys * sizeof(Key),
                            stats.layerStates};
    });

    next.clear();
    bool violated = false;
    Key first{};
    std::uint8_t firstMask = 0;
    for (const Key& s : cur) {
      const bool successors = options.exploreAll || !violated;
      const StateCheck c = model.expand(s, successors, [&](const Key& n) { next.push_back(n); });
      if (options.listener) options.listener->onState(0, std::span<const Word>(s.data(), K), c);
      stats.transitions += c.transitions;
      if (c.violations != 0) {
        for (std::size_t p = 0; p < 3; ++p) stats.violations[p] += (c.violations >> p) & 1u;
        if (!violated || keyLess(s, first)) first = s, firstMask = c.violations;
        violated = true;
      }
    }
    stats.states += states;
    stats.protocolStates += cur.size();
    stats.layerStates.push_back(states);
    stats.layers = layer + 1;
    if (options.listener) options.listener->onLayerEnd(layer, stats);

    if (violated && path.empty()) {
      stats.counterexampleViolations = firstMask;
      stats.counterexampleLayer = layer;
      const auto lookup = [&](std::size_t j, const Key& candidate) -> std::span<const Key> {
        const std::span<const Key> prior = layerOf(j);
        const auto [lo, hi] = std::equal_range(prior.begin(), prior.end(), candidate, structureLess);
        return {lo, hi};
      };
      if (!search::walkBack(model, first, layer, lookup, path))
        throw std::logic_error("cairn internal error: a counterexample could not be walked back");
      if (!options.exploreAll) break;
    }

    std::sort(next.begin(), next.end(), keyLess);
    next.erase(std::unique(next.begin(), next.end(), keyEqual), next.end());
    if (next.empty()) break;
    keys.insert(keys.end(), next.begin(), next.end());
    begin.push_back(keys.size());
    peakKeys = keys.size();
  }
  stats.peakMemoryBytes = peakKeys * sizeof(Key);
  stats.seconds = guard.elapsed();

  // The counterexample, worded as the explorer words it.
  if (!path.empty()) {
    v.verdict = Verdict::Counterexample;
    v.counterexample =
        counterexampleOf(design, masks, rules, model, path, stats.counterexampleViolations);
  } else {
    v.verdict = stats.limit == Limit::None ? Verdict::Correct : Verdict::Incomplete;
  }
  return v;
}

}  // namespace

Verification exploreCompact(const geometry::ShapeMap& design, const RuleSet& rules,
                            std::string_view rulesName, const SearchOptions& options) {
  const DesignMasks masks(design);
  const std::size_t k = StructureModel<1>::keyWordsFor(design.size(), rules.protocolBytes());
  // Wider keys mean designs far beyond what this driver is for.
  if (!search::fitsKeyWidth<16>(k)) return explore(design, rules, rulesName, options);
  Verification v = search::withKeyWidth<16>(
      k, rules.protocolBytes(), design.size(),
      [&](auto width) { return run<decltype(width)::value>(design, masks, rules, options); });
  v.rules = std::string(rulesName);
  return v;
}

}  // namespace cairn::verifier
