#include "planner/ScheduleModel.h"

#include <array>
#include <functional>
#include <mutex>
#include <new>
#include <span>
#include <string>
#include <unordered_map>

#include "verifier/KeyCoding.h"
#include "verifier/LayeredSearch.h"
#include "verifier/Property.h"
#include "verifier/SearchListener.h"
#include "verifier/search/KeyWidth.h"

namespace cairn::planner::schedule {

namespace {

// The layer sits in the top kLayerBits bits of the last structure word, above every cell bit.
constexpr std::size_t kLayerBits = 16;
constexpr Word kLayerShift = 64 - kLayerBits;
constexpr Word kLayerMask = ~Word{0} << kLayerShift;

// Words of a key's projection: the cells' padded words, and room for the layer above them.
std::size_t structureWordsFor(std::size_t cells) {
  return std::max(verifier::paddedWordsFor(cells), (cells + kLayerBits + 63) / 64);
}

// The protocol-state sets the search has met, each known by an id that the key carries: a hash
// of its contents, so that the id (and with it the key order, hence the schedule chosen) does
// not depend on which thread met a set first. Two different sets with one hash (never seen with
// a 64-bit hash) take the next free id in the order they are met. Safe from several threads.
class ProtocolSets {
 public:
  Word intern(const std::vector<std::string>& set) {
    std::string joined;
    for (const std::string& s : set) joined += s;
    Word id = std::hash<std::string>{}(joined);
    const std::lock_guard<std::mutex> lock(mutex_);
    for (;; ++id) {
      const auto [it, added] = byId_.try_emplace(id, set);
      if (added || it->second == set) return id;
    }
  }
  std::vector<std::string> get(Word id) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return byId_.at(id);
  }

 private:
  mutable std::mutex mutex_;
  std::unordered_map<Word, std::vector<std::string>> byId_;
};

// A state's key: P's structure words with the layer in the top bits of the last one, then (for
// rule sets with protocol state) the id of its protocol-state set. Padding words are zero.
template <std::size_t K>
class ScheduleModel {
 public:
  static constexpr std::size_t kKeyWords = K;
  using Key = std::array<Word, K>;

  ScheduleModel(const ScheduleProblem& e, unsigned robots, std::size_t best)
      : e_(e), robots_(robots), best_(best), words_(structureWordsFor(e.cells())),
        stateful_(e.protocolBytes() != 0) {}

  std::size_t structureWords() const { return words_; }

  Key initial() const {
    const Node n = e_.initial();
    return keyOf(n.p, 0, n.protocols);
  }

  template <class Emit>
  verifier::StateCheck expand(const Key& s, bool successors, Emit&& emit) const {
    verifier::StateCheck c;
    const Node node = nodeOf(s);
    if (node.p == e_.all()) {
      c.violations = verifier::bitOf(verifier::Property::DeadEnd);  // "the goal", see the header
      return c;
    }
    const std::size_t layer = layerOf(s);
    if (!successors || firstLayer(s) < layer) return c;
    RoundEnumerator rounds(e_, robots_);
    const std::size_t n = e_.cells();
    rounds.run(node, [&](const std::vector<std::size_t>&, const SubsetEntry& full) {
      const std::size_t remaining = n - full.p.count();
      if (layer + 1 + (remaining + robots_ - 1) / robots_ >= best_) return true;
      emit(keyOf(full.p, layer + 1, full.protocols));
      ++c.transitions;
      return true;
    });
    return c;
  }

  // P minus each set of 1 to K of its sites other than the marker, smaller sets first, then in
  // lexicographic order of the sites' indices; the layer one less.
  template <class F>
  void predecessors(const Key& s, F&& f) const {
    const std::size_t layer = layerOf(s);
    if (layer == 0) return;
    const Bits p = bitsOf(s);
    const Bits marker = e_.initial().p;
    std::vector<std::size_t> sites;
    p.forEach([&](std::size_t i) {
      if (!marker.test(i)) sites.push_back(i);
    });
    std::vector<std::size_t> chosen;
    bool done = false;
    const auto pick = [&](auto& self, std::size_t from, std::size_t size) -> void {
      if (chosen.size() == size) {
        Bits q = p;
        for (std::size_t i : chosen) q.w[i >> 6] &= ~(Word{1} << (i & 63));
        Key c{};
        for (std::size_t w = 0; w < words_; ++w) c[w] = q.w[w];
        c[words_ - 1] |= Word{layer - 1} << kLayerShift;
        done = f(static_cast<const Key&>(c));
        return;
      }
      for (std::size_t j = from; j < sites.size() && !done; ++j) {
        chosen.push_back(sites[j]);
        self(self, j + 1, size);
        chosen.pop_back();
      }
    };
    for (std::size_t size = 1; size <= robots_ && size <= sites.size() && !done; ++size)
      pick(pick, 0, size);
  }

  static std::size_t layerOf(const Key& s, std::size_t words) {
    return static_cast<std::size_t>(s[words - 1] >> kLayerShift);
  }
  std::size_t layerOf(const Key& s) const { return layerOf(s, words_); }

  Bits bitsOf(const Key& s) const {
    Bits p{};
    for (std::size_t w = 0; w < words_; ++w) p.w[w] = s[w];
    p.w[words_ - 1] &= ~kLayerMask;
    return p;
  }

  std::vector<std::vector<Cell>> roundsOf(const std::vector<Key>& path) const {
    std::vector<std::vector<Cell>> rounds;
    for (std::size_t l = 1; l < path.size(); ++l) {
      const Bits before = bitsOf(path[l - 1]);
      Bits added = bitsOf(path[l]);
      for (std::size_t w = 0; w < words_; ++w) added.w[w] &= ~before.w[w];
      rounds.push_back(e_.cellsOf(added));
    }
    return rounds;
  }

  // The node of `key` without its layer, and the first layer that held it: what the model's
  // listener records at each layer end, and expand() reads.
  struct NodeHash {
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>(verifier::key_coding::hashOf<K>(k));
    }
  };
  Key nodeKey(const Key& s) const {
    Key k = s;
    k[words_ - 1] &= ~kLayerMask;
    return k;
  }
  void recordLayer(const std::vector<Key>& keys, std::size_t layer) {
    for (const Key& k : keys) firstLayer_.try_emplace(nodeKey(k), static_cast<std::uint16_t>(layer));
  }

 private:
  std::size_t firstLayer(const Key& s) const {
    const auto it = firstLayer_.find(nodeKey(s));
    return it == firstLayer_.end() ? layerOf(s) : it->second;
  }

  Node nodeOf(const Key& s) const {
    Node n;
    n.p = bitsOf(s);
    if (stateful_)
      n.protocols = sets_.get(s[words_]);
    else
      n.protocols.assign(1, std::string());
    return n;
  }
  Key keyOf(const Bits& p, std::size_t layer, const std::vector<std::string>& protocols) const {
    Key k{};
    for (std::size_t w = 0; w < words_; ++w) k[w] = p.w[w];
    k[words_ - 1] |= Word{layer} << kLayerShift;
    if (stateful_) k[words_] = sets_.intern(protocols);
    return k;
  }

  const ScheduleProblem& e_;
  unsigned robots_;
  std::size_t best_;
  std::size_t words_;
  bool stateful_;
  mutable ProtocolSets sets_;
  // Written between layers only (by the listener's onLayerEnd, when no thread expands), read by
  // expand(): so no lock.
  std::unordered_map<Key, std::uint16_t, NodeHash> firstLayer_;
};

// Collects each thread's states of a layer and hands them to the model when the layer ends.
template <std::size_t K>
class FirstLayerListener final : public verifier::SearchListener {
 public:
  using Key = typename ScheduleModel<K>::Key;
  explicit FirstLayerListener(ScheduleModel<K>& model) : model_(model) {}
  void start(unsigned threads) override { local_.assign(threads, {}); }
  void onState(unsigned thread, std::span<const Word> key, const verifier::StateCheck&) override {
    Key k;
    std::copy(key.begin(), key.end(), k.begin());
    local_[thread].push_back(k);
  }
  void onLayerEnd(std::size_t layer, const verifier::SearchStats&) override {
    for (std::vector<Key>& l : local_) {
      model_.recordLayer(l, layer);
      l.clear();
    }
  }

 private:
  ScheduleModel<K>& model_;
  std::vector<std::vector<Key>> local_;
};

template <std::size_t K>
ExactResult run(const ScheduleProblem& e, const ScheduleOptions& o, std::size_t best) {
  ScheduleModel<K> model(e, o.robots, best);
  FirstLayerListener<K> listener(model);
  verifier::SearchOptions search;
  static_cast<verifier::SearchLimits&>(search) = o;
  search.threads = o.threads;
  search.listener = &listener;
  ExactResult r;
  try {
    verifier::LayeredSearch<ScheduleModel<K>> layered(model, search);
    const verifier::SearchStats stats = layered.run();
    r.states = stats.states;
    r.limit = stats.limit;
    if (!layered.path().empty() && stats.limit == verifier::Limit::None) {
      r.rounds = model.roundsOf(layered.path());
      r.found = r.rounds.size() < best;
    }
  } catch (const std::bad_alloc&) {
    r.limit = verifier::Limit::Memory;
  }
  return r;
}

}  // namespace

ExactResult exactSchedule(const ScheduleProblem& e, const ScheduleOptions& o, std::size_t best) {
  const std::size_t words = structureWordsFor(e.cells()) + (e.protocolBytes() != 0 ? 1 : 0);
  return verifier::search::withKeyWidth(words, e.protocolBytes(), e.cells(), [&](auto width) {
    return run<decltype(width)::value>(e, o, best);
  });
}

}  // namespace cairn::planner::schedule
