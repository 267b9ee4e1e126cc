#include "planner/ScheduleModel.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <functional>
#include <mutex>
#include <new>
#include <span>
#include <string>
#include <unordered_map>

#include "verifier/Interrupt.h"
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
//
// Memory: the sets ask `budget` for room in chunks of kChunkBytes (so that the budget, which may
// read the resident set, is not asked once a set), a new chunk once a stored set has filled the
// last: one set past what was granted at most. The budget records a refusal itself.
class ProtocolSets {
 public:
  template <class Budget>
  Word intern(const std::vector<std::string>& set, Budget&& budget) {
    std::string joined;
    for (const std::string& s : set) joined += s;
    Word id = std::hash<std::string>{}(joined);
    const std::lock_guard<std::mutex> lock(mutex_);
    for (;; ++id) {
      const auto [it, added] = byId_.try_emplace(id, set);
      if (added) {
        used_ += kEntryBytes + set.capacity() * sizeof(std::string);
        for (const std::string& s : set) used_ += s.capacity() + 1;
        if (used_ > granted_) {
          const std::size_t more = std::max(used_ - granted_, kChunkBytes);
          if (budget(more)) granted_ += more;
        }
      }
      if (added || it->second == set) return id;
    }
  }
  std::vector<std::string> get(Word id) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return byId_.at(id);
  }

 private:
  // A hash node (key, vector, link, cached hash, the allocator's header) and its bucket.
  static constexpr std::size_t kEntryBytes =
      sizeof(Word) + sizeof(std::vector<std::string>) + 3 * sizeof(void*) + 16;
  static constexpr std::size_t kChunkBytes = std::size_t{64} << 10;
  mutable std::mutex mutex_;
  std::unordered_map<Word, std::vector<std::string>> byId_;
  std::size_t used_ = 0, granted_ = 0;  // bytes: held (estimated), and granted by the budget
};

// A state's key: P's structure words with the layer in the top bits of the last one, then (for
// rule sets with protocol state) the id of its protocol-state set. Padding words are zero.
//
// Alongside the layered search, the model keeps what the breadth-first loop it replaced kept, so
// that it returns the schedule that loop returned and counts what it counted: each node's first
// layer and its discovery rank there (the order in which that loop appended it: by its first
// discoverer's rank, then by the round's place in the discoverer's enumeration), and the rounds
// generated. Layer l + 1's ranks are settled when layer l ends (onLayerEnd), from the
// (discoverer rank, round place) pairs that expand() recorded; expand() only reads them.
//
// Memory: these side tables ask the layered search's budget (setBudget: its chargeModelMemory,
// which counts them against --max-memory with the search's own pool) before they grow: the
// discovery lists by their capacity, the node table a chunk of kNodeChunk entries at a time, the
// protocol sets in chunks (ProtocolSets). A refusal stops the search (Limit::Memory, through
// memoryRefused()), and nothing the model holds afterwards is used for a result.
template <std::size_t K>
class ScheduleModel {
 public:
  static constexpr std::size_t kKeyWords = K;
  using Key = std::array<Word, K>;

  ScheduleModel(const ScheduleProblem& e, const ScheduleOptions& o, std::size_t best)
      : e_(e),
        robots_(o.robots),
        best_(best),
        maxGenerated_(o.maxStates),
        cancel_(o.cancel),
        words_(structureWordsFor(e.cells())),
        stateful_(e.protocolBytes() != 0) {
    nodes_.emplace(nodeKey(initial()), NodeInfo{0, 0, 0});
  }

  std::size_t structureWords() const { return words_; }

  Key initial() const {
    const Node n = e_.initial();
    return keyOf(n.p, 0, n.protocols);
  }

  template <class Emit>
  verifier::StateCheck expand(const Key& s, bool successors, Emit&& emit) const {
    verifier::StateCheck c;
    // Past the budget (endLayer), the layer after is expanded as a dead end: no successors and
    // no goal, so the search ends there without a path.
    if (budgetHit_) return c;
    if (bitsOf(s) == e_.all()) {
      c.violations = verifier::bitOf(verifier::Property::DeadEnd);  // "the goal", see the header
      return c;
    }
    const std::size_t layer = layerOf(s);
    const auto it = nodes_.find(nodeKey(s));
    // A node first reached in fewer rounds: the old loop never put it in this layer.
    if (!successors || it == nodes_.end() || it->second.layer != layer) return c;
    const bool record = recording_;
    const std::uint64_t rank = it->second.rank;
    const Node node = nodeOf(s);
    std::vector<Discovery> found;
    std::uint64_t place = 0;
    // Past the budget within this layer, only a complete successor is still kept: the old loop
    // either reached it within its budget or stopped, which the layer end decides from every
    // state's round count, while the layer's other successors would only take memory.
    const bool cutLayer = record && layerCut_.load(std::memory_order_relaxed);
    RoundEnumerator rounds(e_, robots_);
    const std::size_t n = e_.cells();
    bool cut = false;
    rounds.run(node, [&](const std::vector<std::size_t>&, const SubsetEntry& full) {
      // One state may have thousands of rounds (K = 4 on 36 cells: milliseconds each), and the
      // layered search polls between pieces of hundreds of states: so a cancel or an interrupt is
      // also looked for here, every 64 rounds. A state cut short is never used: the search stops
      // at its next poll, which sees the same flag, and reports Interrupted. Never in the
      // walk-back, which must see every transition of the discovery tree.
      if (record && (place & 63) == 63 && cancelled()) {
        cut = true;
        return false;
      }
      const std::uint64_t here = place++;
      const std::size_t remaining = n - full.p.count();
      if (layer + 1 + (remaining + robots_ - 1) / robots_ >= best_) return true;
      if (cutLayer && remaining != 0) return true;
      const Key next = keyOf(full.p, layer + 1, full.protocols, remaining == 0);
      // After the search (the walk-back): the transitions of the old loop's discovery tree only,
      // so that the walk-back takes each node's first discoverer, as its parent links did.
      if (!record && !discoveredBy(next, remaining == 0, rank)) return true;
      emit(next);
      ++c.transitions;
      if (record) found.push_back({rank, here, nodeKey(next), remaining == 0});
      return true;
    });
    if (record && !cut) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (reserveFor(discovered_, found.size()) && reserveFor(expanded_, 1)) {
        discovered_.insert(discovered_.end(), found.begin(), found.end());
        expanded_.push_back({rank, place});
      }
      layerRounds_ += place;
      if (maxGenerated_ != 0 && generated_ + layerRounds_ > maxGenerated_)
        layerCut_.store(true, std::memory_order_relaxed);
    }
    return c;
  }

  // P minus each set of 1 to K of its sites other than the marker, smaller sets first, then
  // lexicographically. Without protocol state, only s's first discoverer (the one candidate
  // whose successor s is after the search, see expand()).
  template <class F>
  void predecessors(const Key& s, F&& f) const {
    const std::size_t layer = layerOf(s);
    if (layer == 0) return;
    const Bits p = bitsOf(s);
    std::uint64_t parent = completeParent_;
    if (p != e_.all()) {
      const auto it = nodes_.find(nodeKey(s));
      if (it == nodes_.end()) return;
      parent = it->second.parent;
    }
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
        if (stateful_) {
          done = f(static_cast<const Key&>(c));
          return;
        }
        const auto it = nodes_.find(nodeKey(c));
        if (it != nodes_.end() && it->second.layer == layer - 1 && it->second.rank == parent)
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

  std::size_t layerOf(const Key& s) const {
    return static_cast<std::size_t>(s[words_ - 1] >> kLayerShift);
  }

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

  // Layer `layer` has been expanded (and no thread runs): ranks layer + 1's new nodes, counts the
  // rounds the old loop would have generated by now and stops the search where its budget would
  // have stopped that loop.
  void endLayer(std::size_t layer) {
    if (!recording_) return;
    std::sort(discovered_.begin(), discovered_.end(), [](const Discovery& a, const Discovery& b) {
      return a.rank != b.rank ? a.rank < b.rank : a.place < b.place;
    });
    std::sort(expanded_.begin(), expanded_.end());
    const Discovery* complete = nullptr;
    for (const Discovery& d : discovered_)
      if (d.complete) {
        complete = &d;
        break;
      }
    std::uint64_t generated = generated_;
    if (complete != nullptr) {
      // The old loop stopped at the first complete node it generated.
      for (const auto& [rank, rounds] : expanded_)
        if (rank < complete->rank) generated += rounds;
      generated += complete->place + 1;
      completeParent_ = complete->rank;
      recording_ = false;  // what follows is the walk-back
    } else {
      for (const auto& [rank, rounds] : expanded_) generated += rounds;
      std::uint64_t next = 0;
      for (const Discovery& d : discovered_) {
        if (nodes_.size() == nodesCharged_) {
          if (!charge(kNodeChunk * kNodeBytes)) break;
          nodesCharged_ += kNodeChunk;
        }
        if (nodes_
                .try_emplace(d.node, NodeInfo{static_cast<std::uint16_t>(layer + 1), next, d.rank})
                .second)
          ++next;
      }
    }
    generated_ = generated;
    if (maxGenerated_ != 0 && generated_ > maxGenerated_) {
      budgetHit_ = true;
    }
    discovered_.clear();
    expanded_.clear();
    layerRounds_ = 0;
    layerCut_ = false;
  }

  // What the side tables ask before they grow: bytes -> whether they may (a refusal stops the
  // search). Unset: no accounting.
  void setBudget(std::function<bool(std::size_t)> budget) { budget_ = std::move(budget); }
  bool memoryRefused() const { return memoryRefused_.load(); }

  bool budgetHit() const { return budgetHit_; }
  std::uint64_t generated() const { return budgetHit_ ? maxGenerated_ + 1 : generated_; }

 private:
  struct NodeHash {
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>(verifier::key_coding::hashOf<K>(k));
    }
  };
  struct NodeInfo {
    std::uint16_t layer;   // the first that reached it
    std::uint64_t rank;    // its place in that layer of the old loop
    std::uint64_t parent;  // the rank of its first discoverer, in the layer before
  };
  struct Discovery {
    std::uint64_t rank;   // of the node expanded
    std::uint64_t place;  // of the round in its enumeration
    Key node;             // the successor, without its layer
    bool complete;
  };

  // A node table entry as std::unordered_map holds it (key and info, the link, the cached hash,
  // the allocator's header) and its share of the bucket array (up to two buckets a node, the
  // table doubling at load 1).
  static constexpr std::size_t kNodeBytes =
      sizeof(Key) + sizeof(NodeInfo) + 2 * sizeof(void*) + 16 + 2 * sizeof(void*);
  static constexpr std::size_t kNodeChunk = 1024;

  bool cancelled() const {
    return (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) ||
           verifier::interruptRequested();
  }
  bool charge(std::size_t bytes) const {
    if (!budget_ || budget_(bytes)) return true;
    memoryRefused_.store(true);  // the layered search has stopped itself
    return false;
  }
  // Room in v for `more` entries, the growth asked of the budget first. \pre mutex_ is held.
  template <class V>
  bool reserveFor(V& v, std::size_t more) const {
    const std::size_t need = v.size() + more;
    if (need <= v.capacity()) return true;
    const std::size_t cap = std::max(need, 2 * v.capacity());
    if (!charge((cap - v.capacity()) * sizeof(typename V::value_type))) return false;
    v.reserve(cap);
    return true;
  }

  Key nodeKey(const Key& s) const {
    Key k = s;
    k[words_ - 1] &= ~kLayerMask;
    return k;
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
  // A complete structure's protocol states are of no further use: its key carries none, so that
  // a layer holds one complete state.
  Key keyOf(const Bits& p, std::size_t layer, const std::vector<std::string>& protocols,
            bool complete = false) const {
    Key k{};
    for (std::size_t w = 0; w < words_; ++w) k[w] = p.w[w];
    k[words_ - 1] |= Word{layer} << kLayerShift;
    if (stateful_ && !complete)
      k[words_] = sets_.intern(protocols, [this](std::size_t bytes) { return charge(bytes); });
    return k;
  }
  // Whether the node expanded with rank `rank` first discovered `next` (a key of the layer after).
  bool discoveredBy(const Key& next, bool complete, std::uint64_t rank) const {
    if (complete) return rank == completeParent_;
    const auto it = nodes_.find(nodeKey(next));
    return it != nodes_.end() && it->second.layer == layerOf(next) && it->second.parent == rank;
  }

  const ScheduleProblem& e_;
  unsigned robots_;
  std::size_t best_;
  std::uint64_t maxGenerated_;
  const std::atomic<bool>* cancel_;  // the caller's, as the layered search polls it too
  std::size_t words_;
  bool stateful_;
  mutable ProtocolSets sets_;
  // Written between layers only (endLayer), read by expand() and predecessors(): so no lock.
  std::unordered_map<Key, NodeInfo, NodeHash> nodes_;
  std::size_t nodesCharged_ = 0;  // entries of nodes_ the budget has granted
  std::function<bool(std::size_t)> budget_;
  mutable std::atomic<bool> memoryRefused_{false};
  bool recording_ = true;
  std::uint64_t completeParent_ = 0;  // the first discoverer of the complete structure
  std::uint64_t generated_ = 0;
  bool budgetHit_ = false;
  // What the layer being expanded discovered: appended by expand() under the lock.
  mutable std::mutex mutex_;
  mutable std::vector<Discovery> discovered_;
  mutable std::vector<std::pair<std::uint64_t, std::uint64_t>> expanded_;  // rank, rounds
  // The rounds the layer's expanded states have generated so far, and whether that took the
  // count past the budget (expand() then keeps complete successors only).
  mutable std::atomic<std::uint64_t> layerRounds_{0};
  mutable std::atomic<bool> layerCut_{false};
};

// Hands each layer end to the model.
template <std::size_t K>
class LayerEnds final : public verifier::SearchListener {
 public:
  explicit LayerEnds(ScheduleModel<K>& model) : model_(model) {}
  void onState(unsigned, std::span<const Word>, const verifier::StateCheck&) override {}
  void onLayerEnd(std::size_t layer, const verifier::SearchStats&) override {
    model_.endLayer(layer);
  }

 private:
  ScheduleModel<K>& model_;
};

template <std::size_t K>
ExactResult run(const ScheduleProblem& e, const ScheduleOptions& o, std::size_t best) {
  ScheduleModel<K> model(e, o, best);
  LayerEnds<K> listener(model);
  verifier::SearchOptions search;
  static_cast<verifier::SearchLimits&>(search) = o;
  search.maxStates = 0;  // the model counts the budget (rounds generated), as the old loop did
  // The caller's flag itself, so that the layered search polls it where it polls the clock:
  // between pieces of a layer's expansion and between buckets of its merges.
  search.cancel = o.cancel;
  search.threads = o.threads;
  search.listener = &listener;
  // The model's successors depend on what it has recorded so far (it stops generating past its
  // budget), so a layer could not be re-derived for the walk-back: every layer is kept.
  search.storedLayerGap = 1;
  ExactResult r;
  try {
    verifier::LayeredSearch<ScheduleModel<K>> layered(model, search);
    model.setBudget([&layered](std::size_t bytes) { return layered.chargeModelMemory(bytes); });
    const verifier::SearchStats stats = layered.run();
    r.memoryBytes = stats.peakMemoryBytes;
    r.limit = model.memoryRefused() ? verifier::Limit::Memory
              : model.budgetHit()   ? verifier::Limit::States
                                    : stats.limit;
    if (!layered.path().empty() && r.limit == verifier::Limit::None) {
      r.rounds = model.roundsOf(layered.path());
      r.found = r.rounds.size() < best;
    }
  } catch (const std::bad_alloc&) {
    r.limit = verifier::Limit::Memory;
  }
  r.states = model.generated();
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
