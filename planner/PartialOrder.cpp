#include "planner/PartialOrder.h"

#include <algorithm>
#include <array>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/topological_sort.hpp>
#include <boost/graph/transitive_reduction.hpp>
#include <cstring>
#include <stdexcept>

#include "verifier/DesignMasks.h"
#include "verifier/Interrupt.h"

namespace cairn::planner {

using verifier::kMaxWords;
using verifier::Word;

namespace {

using Bits = std::array<Word, kMaxWords>;

// Keys of one word: P itself (designs of at most 64 cells, no protocol state).
struct WordCodec {
  const verifier::RuleSet& rules;
  Word initial(std::size_t marker) const { return Word{1} << marker; }
  Bits structure(Word k) const { return Bits{k}; }
  void expand(Word k, std::vector<Word>& out) const {
    Word a = 0;
    rules.attachable({std::span<const Word>(&k, 1)}, {},
                     verifier::CellSetRef{std::span<Word>(&a, 1)});
    for (; a != 0; a &= a - 1) out.push_back(k | (a & (~a + 1)));
  }
};

// Keys of P's words followed by the protocol bytes.
struct StringCodec {
  const verifier::RuleSet& rules;
  std::size_t words;
  std::size_t protocolBytes;
  std::string initial(std::size_t marker) const {
    std::string k(words * sizeof(Word) + protocolBytes, '\0');
    Bits p{};
    p[marker >> 6] |= Word{1} << (marker & 63);
    std::memcpy(k.data(), p.data(), words * sizeof(Word));
    if (protocolBytes != 0) rules.initialProtocol(protocolOf(k));
    return k;
  }
  Bits structure(const std::string& k) const {
    Bits p{};
    std::memcpy(p.data(), k.data(), words * sizeof(Word));
    return p;
  }
  void expand(const std::string& k, std::vector<std::string>& out) const {
    const Bits p = structure(k);
    Bits a{};
    rules.attachable({std::span<const Word>(p.data(), words)}, constProtocolOf(k),
                     verifier::CellSetRef{std::span<Word>(a.data(), words)});
    for (std::size_t w = 0; w < words; ++w)
      for (Word v = a[w]; v != 0; v &= v - 1) {
        const std::size_t site = w * 64 + static_cast<std::size_t>(std::countr_zero(v));
        std::string n = k;
        Bits q = p;
        q[w] |= v & (~v + 1);
        std::memcpy(n.data(), q.data(), words * sizeof(Word));
        if (protocolBytes != 0)
          rules.attach({std::span<const Word>(p.data(), words)}, constProtocolOf(k), site,
                       protocolOf(n));
        out.push_back(std::move(n));
      }
  }
  std::span<std::uint8_t> protocolOf(std::string& k) const {
    return {reinterpret_cast<std::uint8_t*>(k.data()) + words * sizeof(Word), protocolBytes};
  }
  std::span<const std::uint8_t> constProtocolOf(const std::string& k) const {
    return {reinterpret_cast<const std::uint8_t*>(k.data()) + words * sizeof(Word),
            protocolBytes};
  }
};

// Layer by layer; calls onStructure once per distinct P of each layer. Returns false when the
// cap stopped it.
template <class Codec, class OnStructure>
bool enumerateLayers(const Codec& codec, std::size_t marker, const PartialOrderOptions& o,
                     PartialOrder& result, OnStructure&& onStructure) {
  using Key = decltype(codec.initial(marker));
  std::vector<Key> layer{codec.initial(marker)};
  std::vector<Bits> structures;
  while (!layer.empty()) {
    result.protocolStates += layer.size();
    structures.clear();
    for (const Key& k : layer) structures.push_back(codec.structure(k));
    std::sort(structures.begin(), structures.end());
    structures.erase(std::unique(structures.begin(), structures.end()), structures.end());
    result.states += structures.size();
    for (const Bits& p : structures) onStructure(p);
    ++result.layers;
    if (o.progress) o.progress(result.layers, result.protocolStates);
    std::vector<Key> next;
    for (const Key& k : layer) {
      if (verifier::interruptRequested()) return false;
      codec.expand(k, next);
      if (next.size() > 2 * o.maxStates + 1024) {
        // Bound memory before the layer is complete too.
        std::sort(next.begin(), next.end());
        next.erase(std::unique(next.begin(), next.end()), next.end());
        if (result.protocolStates + next.size() > o.maxStates) return false;
      }
    }
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    if (result.protocolStates + next.size() > o.maxStates) return false;
    layer = std::move(next);
  }
  return true;
}

bool testBit(const Bits& b, std::size_t i) { return (b[i >> 6] >> (i & 63)) & 1u; }

}  // namespace

PartialOrder computePartialOrder(const geometry::ShapeMap& design, const verifier::RuleSet& rules,
                                 const PartialOrderOptions& options) {
  const verifier::DesignMasks masks(design);
  const std::size_t n = design.size();
  const std::size_t words = masks.words();
  PartialOrder result;
  result.cells = design.cells();
  // notBefore[a]: the union of the reachable structures without a; a precedes b iff b is in no
  // such structure (and b is placed in some reachable structure at all).
  std::vector<Bits> notBefore(n, Bits{});
  Bits placed{};
  auto onStructure = [&](const Bits& p) {
    for (std::size_t w = 0; w < words; ++w) placed[w] |= p[w];
    for (std::size_t a = 0; a < n; ++a)
      if (!testBit(p, a))
        for (std::size_t w = 0; w < words; ++w) notBefore[a][w] |= p[w];
  };
  if (rules.protocolBytes() == 0 && n <= 64)
    result.complete =
        enumerateLayers(WordCodec{rules}, masks.markerIndex(), options, result, onStructure);
  else
    result.complete = enumerateLayers(StringCodec{rules, words, rules.protocolBytes()},
                                      masks.markerIndex(), options, result, onStructure);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      if (a != b && testBit(placed, b) && !testBit(notBefore[a], b))
        result.precedes.emplace_back(a, b);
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
