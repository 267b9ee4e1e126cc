#include "verifier/CompactSearch.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

#include "verifier/CounterexampleOf.h"
#include "verifier/DesignMasks.h"
#include "verifier/Interrupt.h"
#include "verifier/StructureModel.h"

namespace cairn::verifier {
namespace {

template <std::size_t K>
Verification run(const geometry::ShapeMap& design, const DesignMasks& masks, const RuleSet& rules,
                 const SearchOptions& options) {
  using Model = StructureModel<K>;
  using Key = typename Model::Key;
  using Clock = std::chrono::steady_clock;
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

  const auto start = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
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
  std::vector<Key> path;
  for (std::size_t layer = 0;; ++layer) {
    const std::span<const Key> cur = layerOf(layer);
    std::uint64_t states = 0;
    for (std::size_t i = 0; i < cur.size(); ++i)
      if (i == 0 || !sameStructure(cur[i - 1], cur[i])) ++states;
    if (options.maxStates != 0 && stats.states + states > options.maxStates) {
      stats.limit = Limit::States;
    } else if (options.timeLimitSeconds > 0 && elapsed() >= options.timeLimitSeconds) {
      stats.limit = Limit::Time;
    } else if (options.maxMemoryBytes != 0 && peakKeys * sizeof(Key) > options.maxMemoryBytes) {
      stats.limit = Limit::Memory;
    } else if (interruptRequested()) {
      stats.limit = Limit::Interrupted;
    }
    if (stats.limit != Limit::None) {
      stats.limitLayer = layer;
      break;
    }

    next.clear();
    bool violated = false;
    Key first{};
    std::uint8_t firstMask = 0;
    for (const Key& s : cur) {
      const bool successors = options.exploreAll || !violated;
      const StateCheck c = model.expand(s, successors, [&](const Key& n) { next.push_back(n); });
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

    if (violated && path.empty()) {
      stats.counterexampleViolations = firstMask;
      stats.counterexampleLayer = layer;
      // Walk back through the first candidate predecessor that leads to the state.
      path.assign(1, first);
      Key at = first;
      for (std::size_t j = layer; j-- > 0;) {
        const std::span<const Key> prior = layerOf(j);
        std::optional<Key> found;
        model.predecessors(at, [&](const Key& candidate) -> bool {
          auto lo = std::lower_bound(prior.begin(), prior.end(), candidate, structureLess);
          for (; lo != prior.end() && sameStructure(*lo, candidate); ++lo) {
            bool hit = false;
            model.expand(*lo, true, [&](const Key& n) { hit = hit || keyEqual(n, at); });
            if (hit) {
              found = *lo;
              return true;
            }
          }
          return false;
        });
        if (!found)
          throw std::logic_error("cairn internal error: a counterexample could not be walked back");
        at = *found;
        path.push_back(at);
      }
      std::reverse(path.begin(), path.end());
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
  stats.seconds = elapsed();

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
  Verification v;
  switch (k) {
    case 1:
      v = run<1>(design, masks, rules, options);
      break;
    case 2:
      v = run<2>(design, masks, rules, options);
      break;
    case 4:
      v = run<4>(design, masks, rules, options);
      break;
    case 8:
      v = run<8>(design, masks, rules, options);
      break;
    case 16:
      v = run<16>(design, masks, rules, options);
      break;
    default:
      // Wider keys mean designs far beyond what this driver is for.
      return explore(design, rules, rulesName, options);
  }
  v.rules = std::string(rulesName);
  return v;
}

}  // namespace cairn::verifier
