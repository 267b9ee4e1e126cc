#pragma once
// The exhaustive layered search: breadth-first over a model whose every transition leads from
// layer k to layer k + 1 (verifier/Model.h), checking every state, deduplicating each layer, and
// keeping earlier layers compressed so that a shortest counterexample can be walked back.
//
// Per layer k, with T threads:
//   A. expand: threads take pieces of layer k, check each state and write its successors into
//      per-thread bucket lists. Buckets are ranges of the key order (verifier/search/KeyBuckets.h:
//      a monotone summary of the key's projection, split further where layer k's keys crowd
//      into one summary, balanced with layer k's distribution), sized so that one bucket's
//      successors fit in the L2 cache. A small per-thread filter drops successors it has just
//      seen, and successors are staged a few cache lines at a time and streamed out.
//   B. deduplicate: threads take whole buckets, insert their successors into an in-cache hash
//      table, sort the distinct keys and append them to layer k + 1; buckets are ordered, so the
//      concatenation is sorted. When layer k + 1 is one of those kept for counterexamples (layer 0
//      and every SearchOptions::storedLayerGap-th), each bucket is also delta-encoded (varints,
//      about 2 bytes a state on square designs) into the thread's byte stream. The walk-back
//      re-derives a layer not kept from the kept one before it (reconstruct()).
// Memory is drawn in 4 KB blocks from one BlockPool and returned as soon as a piece of a layer is
// expanded or a bucket is merged, so the peak follows the widest layer's successors (plus the
// stored layers), not the whole state space.
//
// Results do not depend on the number of threads or their timing: counts are sums, the layer
// order is the key order, and the counterexample is the smallest violating key of the first
// violating layer, walked back through the smallest candidate predecessors.

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <concepts>
#include <cstring>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "verifier/BlockPool.h"
#include "verifier/Interrupt.h"
#include "verifier/MemoryBudget.h"
#include "verifier/ByteStream.h"
#include "verifier/KeyCoding.h"
#include "verifier/Model.h"
#include "verifier/SearchListener.h"
#include "verifier/SearchTypes.h"
#include "verifier/ThreadTeam.h"
#include "verifier/search/HashSet.h"
#include "verifier/search/KeyBuckets.h"
#include "verifier/search/LimitGuard.h"
#include "verifier/search/MemoryMargin.h"
#include "verifier/search/ScratchVector.h"
#include "verifier/search/SortedRuns.h"
#include "verifier/search/DecodedSegments.h"
#include "verifier/search/WalkBack.h"
#include "verifier/search/WorkClaims.h"

namespace cairn::verifier {

namespace search_detail {

// Copies one staged cache line (or key) to its bucket without reading the destination first:
// successors are scattered over hundreds of buckets, and an ordinary store would fetch every
// destination line from memory before overwriting it.
inline void streamCopy(void* dst, const void* src, std::size_t bytes) {
#if defined(__SSE2__)
  for (std::size_t i = 0; i < bytes; i += 16)
    _mm_stream_si128(
        reinterpret_cast<__m128i*>(static_cast<char*>(dst) + i),
        _mm_load_si128(reinterpret_cast<const __m128i*>(static_cast<const char*>(src) + i)));
#else
  std::memcpy(dst, src, bytes);
#endif
}

inline void streamFence() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

}  // namespace search_detail

template <class Model>
class LayeredSearch {
 public:
  using Key = typename Model::Key;
  static constexpr std::size_t K = Model::kKeyWords;

  LayeredSearch(const Model& model, const SearchOptions& options)
      : model_(model),
        options_(options),
        w_(model.structureWords()),
        bucketing_(w_),
        cells_(bucketing_.cells()),
        gap_(std::max<std::uint32_t>(1, options_.storedLayerGap)) {
    if (options_.pool == nullptr) ownPool_ = std::make_unique<BlockPool>();
    pool_ = options_.pool ? options_.pool : ownPool_.get();
    team_ = std::make_unique<ThreadTeam>(options_.threads == 0 ? 1 : options_.threads);
    for (unsigned t = 0; t < team_->size(); ++t) workers_.emplace_back(*pool_);
  }

  ~LayeredSearch() {
    release(current_);
    releaseAcc();
    for (auto& w : workers_) {
      releaseFresh(w);
      w.stream.clear();
    }
    pool_->setLimit(savedLimit_);
  }

  // Runs to the end of the state space, to the first violating layer (unless exploreAll), or to
  // a limit. Call once.
  SearchStats run();

  // The counterexample: keys from the initial state to the violating state, one per layer;
  // empty when no state violated a property.
  const std::vector<Key>& path() const { return path_; }

  // For a model that keeps tables of its own beside the search: `bytes` more of them, asked
  // before they are allocated and counted with the pool against maxMemoryBytes (never given
  // back). False, and the search stops as at its memory limit, when they do not fit. Safe from
  // any thread, during run() too.
  bool chargeModelMemory(std::size_t bytes) { return growScratch(bytes); }

 private:
  static constexpr std::size_t kKeysPerBlock = BlockPool::kBlockBytes / sizeof(Key);
  static_assert(kKeysPerBlock >= 1, "a key must fit in a block");
  // Successor bytes per bucket: its hash table (as many slots as successors) then stays
  // well inside a 1 MB L2 cache.
  static constexpr std::size_t kBucketBytes = std::size_t{192} << 10;

  struct Piece {
    const Key* keys;
    std::uint32_t count;
  };
  struct Layer {
    std::vector<Piece> pieces;
    std::vector<void*> blocks;  // blocks[i] holds pieces[i]; nullptr once given back
    std::uint64_t keys = 0;
    std::uint64_t states = 0;
    std::uint64_t orbitStates = 0;  // the states weighted by their projection's orbit
    std::vector<std::uint32_t> histogram;  // keys per prefix cell
  };
  struct Segment {  // one bucket of a stored layer
    Key first;
    std::uint32_t count = 0;
    std::uint32_t stream = 0;
    std::uint64_t offset = 0;
    std::uint32_t bytes = 0;
  };
  // Successors are staged per bucket in a few cache lines (kStage keys) and written out together;
  // keys of kStageBytes or more are staged one at a time. Four lines rather than one: the flush
  // test (a branch taken in no pattern, once per kStage staged keys) is mispredicted a quarter as
  // often, and the stage of a few hundred buckets still fits in L2.
  static constexpr std::size_t kStageBytes = 256;
  static constexpr std::size_t kStage = sizeof(Key) >= kStageBytes ? 1 : kStageBytes / sizeof(Key);
  struct alignas(64) StageLine {
    Key keys[kStage];
  };
  static_assert(kKeysPerBlock % kStage == 0);
  // A small direct-mapped table of the successors a thread emitted last: siblings in the sorted
  // layer share many successors, and catching them here halves what reaches the buckets. A
  // heuristic only: whatever it misses, deduplication removes. 128 KB (in L2) for one-word
  // keys, never more than 16 K entries nor fewer than 256.
  static constexpr int kFilterBits =
      std::bit_width(std::clamp<std::size_t>((std::size_t{128} << 10) / sizeof(Key), 256,
                                             std::size_t{1} << 14)) -
      1;

  struct UnmergedSuccessors {  // one thread's successors for one bucket
    std::vector<void*> blocks;
    Key* cur = nullptr;
    Key* end = nullptr;
    std::size_t count() const {
      if (blocks.empty()) return 0;
      return (blocks.size() - 1) * kKeysPerBlock +
             static_cast<std::size_t>(cur - static_cast<Key*>(blocks.back()));
    }
  };
  struct MergedSuccessors {  // one bucket's distinct successors so far, sorted, in blocks of its own
    std::vector<void*> blocks;
    std::size_t count = 0;
  };
  struct Worker {
    explicit Worker(BlockPool& pool) : stream(pool) {}
    // phase A
    std::vector<UnmergedSuccessors> fresh;
    std::vector<StageLine> stage;
    // Keys staged per bucket. Not a byte: a store through a character type may alias anything,
    // and the expand loop would reload every table pointer after each one.
    std::vector<std::uint16_t> staged;
    std::vector<Key> filter;
    std::uint64_t transitions = 0;
    std::array<std::uint64_t, 3> violations{};
    std::uint64_t orbitKeys = 0, orbitTransitions = 0;  // weighted by StateCheck::orbit
    std::array<std::uint64_t, 3> orbitViolations{};
    bool violated = false;
    Key firstViolation{};
    std::uint8_t firstMask = 0;
    // merging
    search::HashSet<search::WordKeys<K>> table;
    // Scratch that is written before it is read, so resize() leaves it unwritten.
    search::ScratchVector<Key> uniques;  // a bucket's distinct successors, in insertion order
    search::ScratchVector<Key> merged;
    search::ScratchVector<std::uint8_t> encoded;
    std::vector<void*> released;
    std::vector<std::uint32_t> histogram;
    std::uint64_t keys = 0, states = 0, orbitStates = 0;
    ByteStream stream;
  };

  // The model reduces by symmetry (verifier/Model.h's optional structureOrbit()).
  static constexpr bool kOrbits = requires(const Model& m, const Key& k) { m.structureOrbit(k); };
  // The orbit of a projection under the model's symmetry reduction; 1 without one.
  std::uint64_t structureOrbit(const Key& k) const {
    if constexpr (kOrbits)
      return model_.structureOrbit(k);
    else
      return 1;
  }

  std::uint32_t cellOf(const Key& k) const { return bucketing_.cellOf(k); }

  // Key order and equality, word by word (std::array's operators go through memcmp).
  static bool keyLess(const Key& a, const Key& b) {
    for (std::size_t i = 0; i + 1 < K; ++i)
      if (a[i] != b[i]) return a[i] < b[i];
    return a[K - 1] < b[K - 1];
  }
  static bool keyEqual(const Key& a, const Key& b) {
    Word d = 0;
    for (std::size_t i = 0; i < K; ++i) d |= a[i] ^ b[i];
    return d == 0;
  }
  static Word hashOf(const Key& k) { return key_coding::hashOf<K>(k); }
  // Lexicographic order of the projections (first w_ words).
  bool structureLess(const Key& a, const Key& b) const {
    return key_coding::structureLess<K>(a, b, w_);
  }
  bool sameStructure(const Key& a, const Key& b) const {
    return key_coding::sameStructure<K>(a, b, w_);
  }

  double elapsed() const { return guard_.elapsed(); }
  // An interruption (verifier/Interrupt.h) stops the search the way the clock does, at the same
  // safe points; stopReason() tells the two apart.
  bool timeUp() const { return guard_.clock() != Limit::None; }
  Limit stopReason() const {
    const Limit l = guard_.clock();
    return l == Limit::None ? Limit::Time : l;
  }
  std::uint64_t memoryBytes() const {
    return pool_->bytes() + scratchBytes_.load(std::memory_order_relaxed);
  }
  // Scratch memory outside the pool: counted against the limit by lowering the pool's.
  bool growScratch(std::size_t bytes) {
    if (!roomFor(bytes)) return false;
    const std::uint64_t now = scratchBytes_.fetch_add(bytes) + bytes;
    if (options_.maxMemoryBytes == 0) return true;
    if (pool_->bytes() + now > options_.maxMemoryBytes) {
      memoryStop_.store(true);
      return false;
    }
    pool_->setLimit(options_.maxMemoryBytes - now);
    return true;
  }
  // Whether `bytes` more (a scratch vector about to grow) keep the process under --max-memory,
  // measured by its resident set; stops the search when they do not.
  bool roomFor(std::size_t bytes) {
    if (!guard_.memoryNear(bytes)) return true;
    memoryStop_.store(true);
    return false;
  }
  // Grows `v` to hold `n` keys when the memory allows (false, and the search stops, otherwise).
  template <class Vector>
  bool reserveKeys(Vector& v, std::size_t n) {
    if (n <= v.capacity()) return true;
    if (!roomFor(n * sizeof(Key))) return false;
    v.reserve(n);
    return true;
  }
  void* acquire() {
    // The pool counts only its own blocks; --max-memory bounds the whole process, so every
    // 64 blocks (256 KB) the resident set is compared with the limit as well.
    if (options_.maxMemoryBytes != 0 &&
        acquisitions_.fetch_add(1, std::memory_order_relaxed) % 64 == 0 && guard_.memoryNear()) {
      memoryStop_.store(true);
      return nullptr;
    }
    void* b = nullptr;
    try {
      b = pool_->acquire();
    } catch (const std::bad_alloc&) {
      b = nullptr;  // the system refused a slab (ulimit -v): the same as the limit
    }
    if (b == nullptr) memoryStop_.store(true);
    return b;
  }

  void maybeProgress(std::size_t layer) {
    if (!options_.progress) return;
    const double now = elapsed();
    guard_.progressAt(now, [&] {
      return SearchProgress{layer, statesDone_, now, memoryBytes(), layersDone_};
    });
  }

  void release(Layer& l) {
    const auto given = std::remove(l.blocks.begin(), l.blocks.end(), nullptr);
    if (given != l.blocks.begin())
      pool_->release(std::span<void* const>(l.blocks.data(),
                                            static_cast<std::size_t>(given - l.blocks.begin())));
    l.blocks.clear();
    l.pieces.clear();
  }
  // The current layer's pieces [first, last) are expanded and read no more: their blocks go
  // back to the pool at once, so that the successors written next reuse them (still in cache)
  // instead of touching fresh memory, which costs more than the writes themselves. The layer's
  // peak is then about its successors, not its successors and itself. Each piece is claimed by
  // one thread, so its slot is written by one thread only.
  void releaseExpanded(std::size_t first, std::size_t last) {
    const auto from = current_.blocks.begin() + static_cast<std::ptrdiff_t>(first);
    const auto to = current_.blocks.begin() + static_cast<std::ptrdiff_t>(last);
    pool_->release(std::span<void* const>(&*from, last - first));
    std::fill(from, to, nullptr);
  }
  void releaseFresh(Worker& w) {
    for (UnmergedSuccessors& f : w.fresh) {
      if (!f.blocks.empty())
        pool_->release(std::span<void* const>(f.blocks.data(), f.blocks.size()));
      f = UnmergedSuccessors{};
    }
  }

  void buildBuckets(const Layer& cur);
  // Runs phase f on every thread, or on the calling thread alone when `parallel` is false: a
  // layer of a few thousand states takes less time to expand than the other threads take to
  // wake up and finish.
  template <class F>
  void runPhase(bool parallel, F&& f) {
    if (parallel)
      team_->run(f);
    else
      f(0);
  }
  // Fills mergeOrder_: the buckets by decreasing work (keys to merge), so that a merge phase
  // ends with its smallest buckets and its threads finish close together. Returns the total.
  std::uint64_t orderBuckets();
  void expandPhase(unsigned t, std::size_t layer);
  // The model offers the optional site-set successors of verifier/Model.h.
  static constexpr bool kSiteSuccessors = requires(const Model& m, const Key& k, Key& sites) {
    { m.successorsBySite() } -> std::convertible_to<bool>;
    { m.expandSites(k, sites) } -> std::same_as<StateCheck>;
  };
  void mergePhase(unsigned t, std::size_t layer, bool final);
  void mergeBucket(Worker& w, unsigned t, std::uint32_t b, bool final);
  // Sets `sorted` to the n successors of bucket b without repeats, sorted (in w.uniques or in
  // w.table's lent slots, valid until its next reset); false when out of memory.
  bool distinctFresh(Worker& w, std::uint32_t b, std::size_t n, std::span<const Key>& sorted);
  void storeSegment(Worker& w, unsigned t, std::uint32_t b, std::span<const Key> keys);
  void releaseAcc() {
    for (MergedSuccessors& a : acc_) {
      if (!a.blocks.empty())
        pool_->release(std::span<void* const>(a.blocks.data(), a.blocks.size()));
      a = MergedSuccessors{};
    }
  }
  bool reconstruct(const Key& violating, std::size_t layer);
  const std::vector<Key>& decodeSegment(std::size_t layer, std::size_t index);
  // Whether layer j's keys are stored for the walk-back.
  bool kept(std::size_t j) const { return j % gap_ == 0; }
  // The keys of layer j whose projection is candidate's, sorted: what the stored layer would give.
  std::span<const Key> keysOf(std::size_t j, const Key& candidate);
  // The same for a layer that is not kept, into `out`: the successors with candidate's
  // projection of layer j - 1's keys whose projections are the model's candidate predecessors of
  // it. Every key of layer j is a successor of one of layer j - 1 (the model's contract), whose
  // projection is among those candidates, so nothing is missed; each is checked by expand, so
  // nothing is added.
  void deriveKeysOf(std::size_t j, const Key& candidate, std::vector<Key>& out);

  const Model& model_;
  SearchOptions options_;
  search::LimitGuard guard_{options_};  // after options_, which it reads
  std::size_t w_;
  search::KeyBuckets<K> bucketing_;  // the current layer's buckets
  std::size_t cells_;                // summary cells, of bucketing_
  std::size_t gap_;                  // options_.storedLayerGap, at least 1
  std::unique_ptr<BlockPool> ownPool_;
  BlockPool* pool_ = nullptr;
  std::uint64_t savedLimit_ = 0;
  std::unique_ptr<ThreadTeam> team_;
  std::vector<Worker> workers_;
  std::uint64_t statesDone_ = 0;
  std::vector<std::uint64_t> layersDone_;  // stats.layerStates, for the progress callback

  Layer current_;
  std::uint32_t buckets_ = 1;  // bucketing_.count()
  double fanout_ = 4;  // successors per state of the previous layer, to size the buckets
  std::vector<std::uint64_t> pieceStarts_;  // buildBuckets' scratch

  std::vector<MergedSuccessors> acc_;  // per bucket of the layer being built
  std::vector<std::uint32_t> mergeOrder_;  // the order in which a merge phase takes buckets
  std::vector<std::uint64_t> mergeWork_;   // orderBuckets' scratch
  // Successor blocks written since the last merge, and how many trigger one.
  std::atomic<std::size_t> freshBlocks_{0};
  std::size_t freshBudget_ = 0;
  std::atomic<bool> mergeWanted_{false};

  std::atomic<std::size_t> nextWork_{0};
  std::atomic<bool> layerViolated_{false};
  std::atomic<bool> memoryStop_{false};
  std::atomic<bool> timeStop_{false};
  std::atomic<std::uint64_t> scratchBytes_{0};
  std::atomic<std::uint64_t> acquisitions_{0};

  bool storing_ = true;
  // Per layer, segments in key order; empty for a layer not kept.
  std::vector<std::vector<Segment>> stored_;
  std::vector<Segment> storingNow_;  // per bucket of the layer being built, when it is kept
  // The walk-back's decoded segments: a few MB, enough for the segments that the derivation of
  // one layer not kept reads from the layer before it on the designs measured.
  search::DecodedSegments<Key> decoded_{std::size_t{8} << 20};
  std::vector<Key> derived_;  // keysOf's answer for a layer not kept
  std::vector<std::uint8_t> readBuffer_;

  std::vector<Key> path_;
};

// ---------------------------------------------------------------------------------------------

template <class Model>
SearchStats LayeredSearch<Model>::run() {
  using namespace search_detail;
  guard_.restart();
  savedLimit_ = pool_->limit();
  if (options_.maxMemoryBytes != 0) pool_->setLimit(options_.maxMemoryBytes);
  SearchStats stats;
  if (options_.listener) options_.listener->start(team_->size());

  // Layer 0: the initial state alone.
  {
    void* b = acquire();
    if (b == nullptr) {
      stats.limit = Limit::Memory;
      stats.seconds = elapsed();
      return stats;
    }
    Key* k = static_cast<Key*>(b);
    *k = model_.initial();
    current_.blocks.push_back(b);
    current_.pieces.push_back({k, 1});
    current_.keys = current_.states = 1;
    current_.orbitStates = structureOrbit(*k);
    current_.histogram.assign(cells_, 0);
    current_.histogram[cellOf(*k)] = 1;
    Worker& w0 = workers_[0];
    w0.encoded.clear();
    w0.merged.assign(1, *k);
    storingNow_.assign(1, Segment{});
    storeSegment(w0, 0, 0, w0.merged);
    stored_.push_back(storingNow_);
  }

  for (std::size_t layer = 0;; ++layer) {
    if (options_.maxStates != 0 && stats.states + current_.states > options_.maxStates) {
      stats.limit = Limit::States;
      stats.limitLayer = layer;
      break;
    }
    if (timeUp()) {
      stats.limit = stopReason();
      stats.limitLayer = layer;
      break;
    }
    maybeProgress(layer);

    // A. expand and check layer `layer`. Whenever the successors written exceed the budget,
    // expansion pauses and they are merged into each bucket's sorted set (phase B without the
    // final bookkeeping), so that the successor buffer stays near the budget.
    buildBuckets(current_);
    for (Worker& w : workers_) {
      w.fresh.assign(buckets_, UnmergedSuccessors{});
      w.transitions = 0;
      w.violations = {};
      w.orbitKeys = w.orbitTransitions = 0;
      w.orbitViolations = {};
      w.violated = false;
      w.firstMask = 0;
      w.histogram.assign(cells_, 0);
      w.keys = w.states = w.orbitStates = 0;
    }
    acc_.assign(buckets_, MergedSuccessors{});
    storingNow_.assign(storing_ && kept(layer + 1) ? buckets_ : 0, Segment{});
    const std::uint64_t layerBytes = current_.keys * sizeof(Key);
    const std::uint64_t budget =
        options_.successorBudgetBytes != 0
            ? options_.successorBudgetBytes
            : std::max<std::uint64_t>(std::uint64_t{32} << 20, 2 * layerBytes);
    freshBudget_ = std::max<std::uint64_t>(1, budget / BlockPool::kBlockBytes);
    nextWork_.store(0);
    layerViolated_.store(false);
    std::uint64_t successors = 0;  // written, before merging; sizes the next layer's buckets
    // Below this many states a layer is expanded, and below this many keys merged, on one
    // thread (a few claims' work, a fraction of one bucket's).
    constexpr std::uint64_t kParallelKeys = 4096;
    const bool parallelExpand = current_.keys >= kParallelKeys;
    auto countFresh = [&] {
      for (Worker& w : workers_)
        for (const UnmergedSuccessors& f : w.fresh) successors += f.count();
    };
    for (;;) {
      mergeWanted_.store(false);
      freshBlocks_.store(0);
      runPhase(parallelExpand, [&](unsigned t) { expandPhase(t, layer); });
      if (timeStop_.load() || nextWork_.load() >= current_.pieces.size()) break;
      if (memoryStop_.load()) continue;  // finish checking the layer, without successors
      countFresh();
      // The merge hands out buckets with the same counter.
      const std::size_t next = nextWork_.exchange(0);
      orderBuckets();
      team_->run([&](unsigned t) { mergePhase(t, layer, false); });
      nextWork_.store(next);
      if (memoryStop_.load() || timeStop_.load()) break;
    }
    if (timeStop_.load() || (memoryStop_.load() && nextWork_.load() < current_.pieces.size())) {
      stats.limit = timeStop_.load() ? stopReason() : Limit::Memory;
      stats.limitLayer = layer;
      break;
    }

    countFresh();
    for (Worker& w : workers_) {
      stats.transitions += w.transitions;
      for (std::size_t i = 0; i < 3; ++i) stats.violations[i] += w.violations[i];
      stats.orbits.protocolStates += w.orbitKeys;
      stats.orbits.transitions += w.orbitTransitions;
      for (std::size_t i = 0; i < 3; ++i) stats.orbits.violations[i] += w.orbitViolations[i];
    }
    stats.states += current_.states;
    stats.protocolStates += current_.keys;
    stats.layerStates.push_back(current_.states);
    stats.orbits.states += current_.orbitStates;
    stats.orbits.layerStates.push_back(current_.orbitStates);
    stats.layers = layer + 1;
    if (options_.listener) options_.listener->onLayerEnd(layer, stats);
    statesDone_ = stats.states;
    if (options_.progress) layersDone_ = stats.layerStates;
    fanout_ = current_.keys ? static_cast<double>(successors) / current_.keys : 1;

    if (layerViolated_.load() && path_.empty()) {
      const Worker* best = nullptr;
      for (const Worker& w : workers_)
        if (w.violated && (best == nullptr || keyLess(w.firstViolation, best->firstViolation)))
          best = &w;
      stats.counterexampleViolations = best->firstMask;
      stats.counterexampleLayer = layer;
      if (!reconstruct(best->firstViolation, layer))
        throw std::logic_error("cairn internal error: a counterexample could not be walked back");
      if (!options_.exploreAll) break;
      // Nothing else needs the earlier layers now.
      storing_ = false;
      stored_.clear();
      for (Worker& w : workers_) w.stream.clear();
    }
    if (memoryStop_.load()) {
      stats.limit = Limit::Memory;
      stats.limitLayer = layer + 1;
      break;
    }

    // B. merge the last successors: each bucket's sorted set is layer + 1's share of it.
    release(current_);
    nextWork_.store(0);
    const std::uint64_t toMerge = orderBuckets();
    runPhase(toMerge >= kParallelKeys, [&](unsigned t) { mergePhase(t, layer, true); });

    Layer next;
    next.histogram.assign(cells_, 0);
    for (Worker& w : workers_) {
      next.keys += w.keys;
      next.states += w.states;
      next.orbitStates += w.orbitStates;
      for (std::size_t i = 0; i < cells_; ++i) next.histogram[i] += w.histogram[i];
    }
    for (MergedSuccessors& a : acc_) {
      for (std::size_t i = 0; i < a.blocks.size(); ++i) {
        const std::size_t m = i + 1 < a.blocks.size() ? kKeysPerBlock : a.count - i * kKeysPerBlock;
        next.pieces.push_back(
            {static_cast<const Key*>(a.blocks[i]), static_cast<std::uint32_t>(m)});
      }
      next.blocks.insert(next.blocks.end(), a.blocks.begin(), a.blocks.end());
      a = MergedSuccessors{};
    }
    current_ = std::move(next);
    for (Worker& w : workers_) releaseFresh(w);
    if (storing_) {
      std::vector<Segment> segs;
      for (const Segment& s : storingNow_)
        if (s.count != 0) segs.push_back(s);
      stored_.push_back(std::move(segs));
    }
    if (memoryStop_.load() || timeStop_.load()) {
      stats.limit = memoryStop_.load() ? Limit::Memory : stopReason();
      stats.limitLayer = layer + 1;
      break;
    }
    if (current_.keys == 0) break;  // the last layer had no successors
  }

  stats.peakMemoryBytes = memoryBytes();
  for (const Worker& w : workers_) stats.storedLayerBytes += w.stream.size();
  stats.seconds = elapsed();
  return stats;
}

template <class Model>
void LayeredSearch<Model>::buildBuckets(const Layer& cur) {
  const double expected = static_cast<double>(cur.keys) * std::max(1.0, fanout_);
  const double perBucket = static_cast<double>(kBucketBytes / sizeof(Key));
  const std::size_t wanted = std::min(static_cast<std::size_t>(expected / perBucket) + 1,
                                      search::KeyBuckets<K>::kMaxBuckets);
  // The layer's i-th key: its pieces in order, found by their first positions.
  std::vector<std::uint64_t>& starts = pieceStarts_;
  starts.clear();
  std::uint64_t at = 0;
  for (const Piece& p : cur.pieces) {
    starts.push_back(at);
    at += p.count;
  }
  std::size_t piece = 0;  // the last one read: the build reads runs of keys in order
  const auto keyAt = [&](std::uint64_t i) -> const Key& {
    if (i < starts[piece] || i - starts[piece] >= cur.pieces[piece].count)
      piece = static_cast<std::size_t>(std::upper_bound(starts.begin(), starts.end(), i) -
                                       starts.begin() - 1);
    return cur.pieces[piece].keys[i - starts[piece]];
  };
  bucketing_.build(cur.histogram, cur.keys, wanted, keyAt);
  buckets_ = bucketing_.count();
}

template <class Model>
std::uint64_t LayeredSearch<Model>::orderBuckets() {
  std::vector<std::uint64_t>& work = mergeWork_;
  work.assign(buckets_, 0);
  for (const Worker& w : workers_)
    for (std::uint32_t b = 0; b < buckets_; ++b) work[b] += w.fresh[b].count();
  for (std::uint32_t b = 0; b < buckets_; ++b) work[b] += acc_[b].count;
  mergeOrder_.resize(buckets_);
  for (std::uint32_t b = 0; b < buckets_; ++b) mergeOrder_[b] = b;
  std::sort(mergeOrder_.begin(), mergeOrder_.end(), [&](std::uint32_t a, std::uint32_t b) {
    return work[a] != work[b] ? work[a] > work[b] : a < b;
  });
  std::uint64_t total = 0;
  for (const std::uint64_t n : work) total += n;
  return total;
}

template <class Model>
void LayeredSearch<Model>::expandPhase(unsigned t, std::size_t layer) {
  using namespace search_detail;
  Worker& w = workers_[t];
  const bool stopAtViolation = !options_.exploreAll;
  if (w.filter.size() != (std::size_t{1} << kFilterBits))
    w.filter.assign(std::size_t{1} << kFilterBits, Key{});
  w.stage.resize(buckets_);
  w.staged.assign(buckets_, 0);
  // Moves `n` keys staged for bucket b into its blocks.
  auto flush = [&](std::uint32_t b, std::size_t n) {
    UnmergedSuccessors& f = w.fresh[b];
    if (f.cur == f.end) {
      void* blk = acquire();
      if (blk == nullptr) return;
      f.blocks.push_back(blk);
      f.cur = static_cast<Key*>(blk);
      f.end = f.cur + kKeysPerBlock;
      if (freshBlocks_.fetch_add(1, std::memory_order_relaxed) + 1 >= freshBudget_)
        mergeWanted_.store(true, std::memory_order_relaxed);
    }
    // Whole stages of 16-byte multiples stream (blocks are 64-byte aligned, so every destination is
    // 16-byte aligned then); anything else is copied.
    if (n == kStage && (kStage * sizeof(Key)) % 16 == 0)
      streamCopy(f.cur, w.stage[b].keys, kStage * sizeof(Key));
    else
      std::memcpy(static_cast<void*>(f.cur), w.stage[b].keys, n * sizeof(Key));
    f.cur += n;
  };
  // The successor loop's tables, held in locals so that no store of a key or a count makes the
  // compiler reload them from the worker.
  Key* const filter = w.filter.data();
  StageLine* const stage = w.stage.data();
  std::uint16_t* const staged = w.staged.data();
  // Whether `key` differs from what its filter slot last saw; the slot keeps `key`. The caller
  // stages the key either way and keeps it only when new: about half the successors are filtered,
  // in no pattern a branch predictor could learn, and a mispredicted branch costs more than the
  // bucket look-up.
  auto unseen = [&](const Key& key) {
    // The filter's slot: the multiplicative hash's top bits, without hashOf's final mixing step,
    // which the table's linear probing needs but a direct-mapped filter of 2^14 slots does not.
    Word h;
    if constexpr (K == 1)
      h = key[0] * 0x9E3779B97F4A7C15ull;
    else
      h = hashOf(key);
    Key& seen = filter[static_cast<std::size_t>(h >> (64 - kFilterBits))];
    const bool differs = !keyEqual(seen, key);
    seen = key;
    return differs;
  };
  auto stageOne = [&](const Key& key) {
    const bool isNew = unseen(key);
    const std::uint32_t b = bucketing_.bucketOf(key);
    std::uint16_t& n = staged[b];
    stage[b].keys[n] = key;
    n = static_cast<std::uint16_t>(n + isNew);
    if (n == kStage) {
      flush(b, kStage);
      n = 0;
    }
  };
  // The successor loop for a model that hands over its site set (verifier/Model.h): the sites
  // that leave the parent's bucket unchanged (below the bits its look-up reads) are staged to that
  // bucket with no look-up, its count a local held in a register through the loop; the others
  // take stageOne(). Within each word the low sites come first, as in expand()'s ascending
  // order, so the filter and the stages see the successors in the same order as through expand().
  auto emitSites = [&](const Key& s, const Key& sites) {
    Key same;
    const std::uint32_t pb = bucketing_.bucketOf(s, same);
    Key* const line = stage[pb].keys;
    for (std::size_t i = 0; i < K; ++i) {
      std::uint32_t n = staged[pb];
      for (Word low = sites[i] & same[i]; low != 0; low &= low - 1) {
        Key key = s;
        key[i] |= low & (~low + 1);
        const bool isNew = unseen(key);
        line[n] = key;
        n += isNew;
        if (n == kStage) [[unlikely]] {
          flush(pb, kStage);
          n = 0;
        }
      }
      staged[pb] = static_cast<std::uint16_t>(n);
      for (Word high = sites[i] & ~same[i]; high != 0; high &= high - 1) {
        Key key = s;
        key[i] |= high & (~high + 1);
        stageOne(static_cast<const Key&>(key));
      }
    }
  };
  bool bySites = false;
  if constexpr (kSiteSuccessors) bySites = model_.successorsBySite();
  // At most this many pieces a claim; fewer as the layer's end nears (search/WorkClaims.h).
  constexpr std::size_t kPiecesPerClaim = 4;
  const std::size_t pieces = current_.pieces.size();
  // Each state's check and the sums of them stay in locals: a check whose address went to the
  // listener, or sums in the worker (which a key's store may alias), would be stored and
  // reloaded for every state. The sums join the worker's when the phase ends.
  SearchListener* const listener = options_.listener;
  std::uint64_t transitions = 0, orbitKeys = 0, orbitTransitions = 0;
  for (;;) {
    if (mergeWanted_.load(std::memory_order_relaxed)) break;
    // The size comes from a count another thread may advance before this claim: it only sets
    // how much this thread takes, and fetch_add keeps the claims disjoint whatever it is.
    const std::size_t seen = std::min(nextWork_.load(std::memory_order_relaxed), pieces);
    const std::size_t take = search::claimSize(pieces - seen, team_->size(), kPiecesPerClaim);
    const std::size_t first = nextWork_.fetch_add(take, std::memory_order_relaxed);
    if (first >= pieces || timeStop_.load(std::memory_order_relaxed)) break;
    if (timeUp()) {
      timeStop_.store(true);
      break;
    }
    if (t == 0) maybeProgress(layer);
    const bool successors = !memoryStop_.load(std::memory_order_relaxed) &&
                            !(stopAtViolation && layerViolated_.load(std::memory_order_relaxed));
    const std::size_t last = std::min(pieces, first + take);
    for (std::size_t i = first; i < last; ++i) {
      const Piece& piece = current_.pieces[i];
      for (std::uint32_t j = 0; j < piece.count; ++j) {
        const Key& s = piece.keys[j];
        StateCheck c;
        if constexpr (kSiteSuccessors) {
          if (bySites) {
            Key sites;
            c = model_.expandSites(s, sites);
            if (successors) emitSites(s, sites);
          } else {
            c = model_.expand(s, successors, stageOne);
          }
        } else {
          c = model_.expand(s, successors, stageOne);
        }
        if (listener != nullptr) {
          const StateCheck seen = c;
          listener->onState(t, std::span<const Word>(s.data(), K), seen);
        }
        transitions += c.transitions;
        orbitKeys += c.orbit;
        orbitTransitions += std::uint64_t{c.transitions} * c.orbit;
        if (c.violations != 0) {
          for (std::size_t p = 0; p < 3; ++p) {
            w.violations[p] += (c.violations >> p) & 1u;
            w.orbitViolations[p] += ((c.violations >> p) & 1u) * c.orbit;
          }
          if (!w.violated || keyLess(s, w.firstViolation)) {
            w.violated = true;
            w.firstViolation = s;
            w.firstMask = c.violations;
          }
          layerViolated_.store(true, std::memory_order_relaxed);
        }
      }
    }
    releaseExpanded(first, last);
  }
  w.transitions += transitions;
  w.orbitKeys += orbitKeys;
  w.orbitTransitions += orbitTransitions;
  for (std::uint32_t b = 0; b < buckets_; ++b)
    if (w.staged[b] != 0) flush(b, w.staged[b]);
  streamFence();
}

template <class Model>
void LayeredSearch<Model>::mergePhase(unsigned t, std::size_t layer, bool final) {
  Worker& w = workers_[t];
  for (;;) {
    const std::size_t i = nextWork_.fetch_add(1, std::memory_order_relaxed);
    if (i >= buckets_ || memoryStop_.load(std::memory_order_relaxed) ||
        timeStop_.load(std::memory_order_relaxed))
      break;
    if (timeUp()) {
      timeStop_.store(true);
      break;
    }
    if (t == 0) maybeProgress(final ? layer + 1 : layer);
    mergeBucket(w, t, mergeOrder_[i], final);
  }
}

template <class Model>
bool LayeredSearch<Model>::distinctFresh(Worker& w, std::uint32_t b, std::size_t n,
                                         std::span<const Key>& sorted) {
  // The table stays with the worker, its memory counted against the limit.
  const auto budget = [&](std::size_t bytes) { return growScratch(bytes); };
  // Sized for half of the successors being distinct (about a quarter to a third are, so the
  // load stays near 1/4 and it rarely grows); it grows when more are. Twice that where the
  // storage has the room already (a larger bucket grew it): fewer probes, and no more memory.
  // Never more than the least power of two above two slots a key of a bucket of the intended
  // size (kBucketBytes) before the keys themselves ask for it: the few buckets that come out
  // several times larger would otherwise grow every worker's table to twice that, all of it
  // resident, for a load of 1/5. Buckets near the intended size keep their two slots a key.
  constexpr std::size_t kMaxSlots = std::bit_ceil(2 * (kBucketBytes / sizeof(Key)) + 1);
  static_assert(kMaxSlots >= 64, "the cap stays above the least table");
  const std::size_t slots = std::bit_ceil(std::max<std::size_t>(64, n));
  const std::size_t wanted = 2 * slots <= w.table.storage() ? 2 * slots : slots;
  if (!w.table.reset(std::min(wanted, kMaxSlots), budget)) return false;
  // The table writes each key it adds to w.uniques as well, so that no pass over its slots
  // (four to twelve a distinct key) reads them out. Room for all n: only the first as many as
  // are distinct are written (and made resident).
  w.uniques.clear();
  if (!reserveKeys(w.uniques, n)) return false;
  w.uniques.resize(n);
  Key* added = w.uniques.data();
  // The bits in which the distinct keys differ, which the sort places its digits over, are
  // gathered as the table adds each key.
  key_coding::KeySpread<K> spread;
  // The blocks were written with streaming stores (they are in memory, not in the cache) and
  // lie scattered over the pool, and the hardware's stream prefetch stops at a page boundary,
  // so it would miss the start of each block: the next block (of this worker, or the first of
  // the next worker that has one) is prefetched whole while one is inserted.
  for (std::size_t t = 0; t < workers_.size(); ++t) {
    const UnmergedSuccessors& f = workers_[t].fresh[b];
    for (std::size_t i = 0; i < f.blocks.size(); ++i) {
      const Key* keys = static_cast<const Key*>(f.blocks[i]);
      const std::size_t m =
          i + 1 < f.blocks.size() ? kKeysPerBlock : static_cast<std::size_t>(f.cur - keys);
      const void* next = i + 1 < f.blocks.size() ? f.blocks[i + 1] : nullptr;
      for (std::size_t u = t + 1; u < workers_.size() && next == nullptr; ++u)
        if (!workers_[u].fresh[b].blocks.empty()) next = workers_[u].fresh[b].blocks.front();
      if (next != nullptr)
        for (std::size_t l = 0; l < BlockPool::kBlockBytes; l += 64)
          __builtin_prefetch(static_cast<const char*>(next) + l);
      added = w.table.insertAllInto(std::span<const Key>(keys, m), added, budget, spread);
      if (added == nullptr) return false;
    }
  }
  const std::size_t size = static_cast<std::size_t>(added - w.uniques.data());
  w.uniques.resize(size);
  // The sort's other array: the table's slots, which the distinct keys no longer need (they are
  // in w.uniques) and of which its load limit keeps more than it holds keys; they are resident
  // and in the cache already, where a buffer of its own would be memory touched for this alone,
  // and the next reset() clears them as it would anyway.
  using Table = search::WordKeys<K>;
  static_assert(Table::kLoadNum <= Table::kLoadDen, "the table holds at most a key a slot");
  const std::span<Key> lent = w.table.lendSlots();
  const Key* const result = key_coding::sortKeysIn<K>(w.uniques.data(), lent.data(), size, spread);
  sorted = std::span<const Key>(result, size);
  return true;
}

template <class Model>
void LayeredSearch<Model>::mergeBucket(Worker& w, unsigned t, std::uint32_t b, bool final) {
  using namespace search_detail;
  std::size_t n = 0;
  for (const Worker& u : workers_) n += u.fresh[b].count();
  MergedSuccessors& acc = acc_[b];
  if (n == 0 && (!final || acc.count == 0)) return;

  // The distinct successors written since the last merge, sorted.
  std::span<const Key> fresh;
  if (n != 0 && !distinctFresh(w, b, n, fresh)) return;

  // Merged with what earlier merges of this layer kept, dropping keys seen then: the bucket's set.
  std::span<const Key> set = fresh;
  if (acc.count != 0) {
    w.merged.clear();
    if (!reserveKeys(w.merged, acc.count + fresh.size())) return;
    w.merged.resize(acc.count + fresh.size());
    Key* out = w.merged.data();
    std::size_t j = 0;
    for (std::size_t i = 0; i < acc.blocks.size(); ++i) {
      const Key* keys = static_cast<const Key*>(acc.blocks[i]);
      const std::size_t m =
          i + 1 < acc.blocks.size() ? kKeysPerBlock : acc.count - i * kKeysPerBlock;
      for (std::size_t k = 0; k < m; ++k) {
        while (j < fresh.size() && keyLess(fresh[j], keys[k])) *out++ = fresh[j++];
        if (j < fresh.size() && keyEqual(fresh[j], keys[k])) ++j;
        *out++ = keys[k];
      }
    }
    out = std::copy(fresh.begin() + static_cast<std::ptrdiff_t>(j), fresh.end(), out);
    w.merged.resize(static_cast<std::size_t>(out - w.merged.data()));
    set = w.merged;
  }

  // The successors and the old set of this bucket are no longer needed: their blocks take the
  // new set.
  w.released.clear();
  for (Worker& u : workers_) {
    UnmergedSuccessors& f = u.fresh[b];
    w.released.insert(w.released.end(), f.blocks.begin(), f.blocks.end());
    f = UnmergedSuccessors{};
  }
  w.released.insert(w.released.end(), acc.blocks.begin(), acc.blocks.end());
  if (!w.released.empty())
    pool_->release(std::span<void* const>(w.released.data(), w.released.size()));
  acc = MergedSuccessors{};
  const std::size_t u = set.size();
  for (std::size_t done = 0; done < u;) {
    void* blk = acquire();
    if (blk == nullptr) return;
    acc.blocks.push_back(blk);
    const std::size_t m = std::min(u - done, kKeysPerBlock);
    std::memcpy(blk, set.data() + done, m * sizeof(Key));
    done += m;
  }
  acc.count = u;
  if (!final) return;

  // The set is sorted and each key once: with the whole key as the projection and no symmetry,
  // every key is a state of its own.
  std::uint64_t states = u, orbitStates = u;
  if (w_ < K || kOrbits) {
    states = orbitStates = 0;
    for (std::size_t i = 0; i < u; ++i) {
      if (i == 0 || !sameStructure(set[i - 1], set[i])) {
        ++states;
        orbitStates += structureOrbit(set[i]);
      }
    }
  }
  // cellOf is monotone in the key order: a look-up per run of one cell, not per key.
  const auto cellOfKey = [&](const Key& k) { return cellOf(k); };
  search::countRuns(set, cellOfKey, [&](std::uint32_t cell, std::size_t m) {
    w.histogram[cell] += static_cast<std::uint32_t>(m);
  });
  w.keys += u;
  w.states += states;
  w.orbitStates += orbitStates;
  if (storing_ && !storingNow_.empty() && u != 0) storeSegment(w, t, b, set);
}

template <class Model>
void LayeredSearch<Model>::storeSegment(Worker& w, unsigned t, std::uint32_t b,
                                        std::span<const Key> keys) {
  using namespace search_detail;
  w.encoded.resize(key_coding::maxEncodedBytes<K>(keys.size()));
  std::uint8_t* out = key_coding::encode<K>(keys, w.encoded.data());
  w.encoded.resize(static_cast<std::size_t>(out - w.encoded.data()));
  Segment s;
  s.first = keys.front();
  s.count = static_cast<std::uint32_t>(keys.size());
  s.stream = t;
  s.bytes = static_cast<std::uint32_t>(w.encoded.size());
  if (!w.stream.append(w.encoded, s.offset)) {
    memoryStop_.store(true);
    return;
  }
  storingNow_[b] = s;
}

template <class Model>
const std::vector<typename Model::Key>& LayeredSearch<Model>::decodeSegment(std::size_t layer,
                                                                            std::size_t index) {
  using namespace search_detail;
  return decoded_.get(layer, index, [&](std::vector<Key>& out) {
    const Segment& s = stored_[layer][index];
    readBuffer_.resize(s.bytes);
    workers_[s.stream].stream.read(s.offset, s.bytes, readBuffer_.data());
    out.resize(s.count);
    const std::uint8_t* p = readBuffer_.data();
    key_coding::decode<K>(p, s.count, out.data());
  });
}

template <class Model>
std::span<const typename Model::Key> LayeredSearch<Model>::keysOf(std::size_t j,
                                                                  const Key& candidate) {
  if (!kept(j)) {
    deriveKeysOf(j, candidate, derived_);
    return derived_;
  }
  // All keys with one projection share a bucket, hence one segment: the last segment starting
  // at or below the candidate.
  const auto decode = [&](std::size_t index) -> const auto& { return decodeSegment(j, index); };
  return search::storedKeysOf(stored_[j], candidate, decode,
                              [&](const Key& a, const Key& b) { return structureLess(a, b); });
}

template <class Model>
void LayeredSearch<Model>::deriveKeysOf(std::size_t j, const Key& candidate,
                                        std::vector<Key>& out) {
  out.clear();
  std::vector<Key> earlier;  // layer j - 1's keys of one projection, when it is not kept either
  model_.predecessors(candidate, [&](const Key& q) {
    std::span<const Key> keys;
    if (kept(j - 1)) {
      keys = keysOf(j - 1, q);
    } else {
      deriveKeysOf(j - 1, q, earlier);
      keys = earlier;
    }
    for (const Key& k : keys)
      model_.expand(k, true, [&](const Key& n) {
        if (sameStructure(n, candidate)) out.push_back(n);
      });
    return false;
  });
  std::sort(out.begin(), out.end(), [](const Key& a, const Key& b) { return keyLess(a, b); });
  out.erase(std::unique(out.begin(), out.end(),
                        [](const Key& a, const Key& b) { return keyEqual(a, b); }),
            out.end());
}

template <class Model>
bool LayeredSearch<Model>::reconstruct(const Key& violating, std::size_t layer) {
  const bool found = search::walkBack(
      model_, violating, layer, [&](std::size_t j, const Key& c) { return keysOf(j, c); }, path_);
  decoded_.clear();
  derived_ = {};
  return found;
}

}  // namespace cairn::verifier
