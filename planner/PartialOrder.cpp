#include "planner/PartialOrder.h"

#include <algorithm>
#include <array>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/topological_sort.hpp>
#include <boost/graph/transitive_reduction.hpp>
#include <cstring>
#include <span>
#include <string>
#include <utility>
#include <stdexcept>

#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"
#include "verifier/LayeredSearch.h"
#include "verifier/SearchListener.h"
#include "verifier/StructureModel.h"
#include "verifier/search/KeyWidth.h"

namespace cairn::planner {

using verifier::kMaxWords;
using verifier::Word;

namespace {

// The partial order's model for the layered search: the verifier's (verifier/StructureModel.h)
// with no property checked, so that no state is a counterexample and every reachable state is
// expanded.
template <std::size_t K>
class OrderModel {
 public:
  static constexpr std::size_t kKeyWords = K;
  using Key = typename verifier::StructureModel<K>::Key;

  OrderModel(const verifier::DesignMasks& masks, const verifier::RuleSet& rules)
      : base_(masks, rules) {}
  std::size_t structureWords() const { return base_.structureWords(); }
  Key initial() const { return base_.initial(); }
  template <class Emit>
  verifier::StateCheck expand(const Key& s, bool successors, Emit&& emit) const {
    verifier::StateCheck c = base_.expand(s, successors, std::forward<Emit>(emit));
    c.violations = 0;
    return c;
  }
  template <class F>
  void predecessors(const Key& s, F&& f) const {
    base_.predecessors(s, std::forward<F>(f));
  }

 private:
  verifier::StructureModel<K> base_;
};

// Collects, per thread and merged at each layer end, the union of the reachable structures
// without each cell a (notBefore[a]) and of all of them (placed): a precedes b iff b is placed
// and b is in no structure without a. Union is idempotent, so the states that share a structure
// (protocol states) change nothing.
class OrderListener final : public verifier::SearchListener {
 public:
  OrderListener(std::size_t cells, std::size_t words)
      : cells_(cells), words_(words), notBefore_(cells), placed_{} {}

  void start(unsigned threads) override { local_.assign(threads, Local{cells_}); }
  void onState(unsigned thread, std::span<const Word> key, const verifier::StateCheck&) override {
    Local& l = local_[thread];
    Bits p{};
    for (std::size_t w = 0; w < words_; ++w) p.w[w] = key[w];
    l.placed |= p;
    for (std::size_t a = 0; a < cells_; ++a)
      if (!p.test(a)) l.notBefore[a] |= p;
  }
  void onLayerEnd(std::size_t, const verifier::SearchStats&) override {
    for (Local& l : local_) {
      placed_ |= l.placed;
      for (std::size_t a = 0; a < cells_; ++a) notBefore_[a] |= l.notBefore[a];
      l = Local{cells_};
    }
  }

  bool precedes(std::size_t a, std::size_t b) const {
    return a != b && placed_.test(b) && !notBefore_[a].test(b);
  }

 private:
  using Bits = verifier::CellBits<kMaxWords>;
  struct Local {
    explicit Local(std::size_t cells) : notBefore(cells) {}
    std::vector<Bits> notBefore;
    Bits placed{};
  };
  std::size_t cells_, words_;
  std::vector<Bits> notBefore_;
  Bits placed_;
  std::vector<Local> local_;
};

template <std::size_t K>
verifier::SearchStats enumerate(const verifier::DesignMasks& masks,
                                const verifier::RuleSet& rules,
                                const verifier::SearchOptions& options) {
  const OrderModel<K> model(masks, rules);
  verifier::LayeredSearch<OrderModel<K>> search(model, options);
  return search.run();
}

verifier::SearchStats enumerateWithKeyWidth(std::size_t k, const verifier::DesignMasks& masks,
                                            const verifier::RuleSet& rules,
                                            const verifier::SearchOptions& options) {
  return verifier::search::withKeyWidth(k, rules.protocolBytes(), masks.cells(), [&](auto width) {
    return enumerate<decltype(width)::value>(masks, rules, options);
  });
}

}  // namespace

PartialOrder computePartialOrder(const geometry::ShapeMap& design, const verifier::RuleSet& rules,
                                 const PartialOrderOptions& options) {
  const verifier::DesignMasks masks(design);
  const std::size_t n = design.size();
  PartialOrder result;
  result.cells = design.cells();
  OrderListener listener(n, masks.words());
  verifier::SearchOptions search;
  static_cast<verifier::SearchLimits&>(search) = options;
  search.exploreAll = true;
  search.threads = options.threads;
  search.listener = &listener;
  const std::size_t k =
      verifier::StructureModel<1>::keyWordsFor(n, rules.protocolBytes());
  verifier::SearchStats stats;
  try {
    stats = enumerateWithKeyWidth(k, masks, rules, search);
  } catch (const std::bad_alloc&) {
    // The system refused memory before any limit: incomplete, with what the layers done found.
    stats.limit = verifier::Limit::Memory;
  }
  result.complete = stats.limit == verifier::Limit::None;
  result.states = stats.states;
  result.protocolStates = stats.protocolStates;
  result.layers = stats.layers;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      if (listener.precedes(a, b)) result.precedes.emplace_back(a, b);
  result.reduction = transitiveReduction(n, result.precedes);
  return result;
}

std::vector<std::pair<std::size_t, std::size_t>> transitiveReduction(
    std::size_t vertices, const std::vector<std::pair<std::size_t, std::size_t>>& edges) {
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
  Graph g(vertices);
  for (const auto& [a, b] : edges) boost::add_edge(a, b, g);
  Graph tr;
  std::vector<Graph::vertex_descriptor> toTr(vertices);
  boost::transitive_reduction(g, tr,
                              boost::make_iterator_property_map(
                                  toTr.begin(), boost::get(boost::vertex_index, g)),
                              boost::get(boost::vertex_index, g));
  // tr's vertices are numbered in its own order; map them back.
  std::vector<std::size_t> fromTr(boost::num_vertices(tr));
  for (std::size_t v = 0; v < vertices; ++v) fromTr[toTr[v]] = v;
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (auto [it, end] = boost::edges(tr); it != end; ++it)
    out.emplace_back(fromTr[boost::source(*it, tr)], fromTr[boost::target(*it, tr)]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::size_t> longestChainLayers(
    std::size_t vertices, const std::vector<std::pair<std::size_t, std::size_t>>& edges) {
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
  Graph g(vertices);
  for (const auto& [a, b] : edges) boost::add_edge(a, b, g);
  std::vector<Graph::vertex_descriptor> order;
  boost::topological_sort(g, std::back_inserter(order));  // reverse topological order
  std::vector<std::size_t> layer(vertices, 0);
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    for (auto [e, end] = boost::out_edges(*it, g); e != end; ++e)
      layer[boost::target(*e, g)] = std::max(layer[boost::target(*e, g)], layer[*it] + 1);
  return layer;
}

}  // namespace cairn::planner
