// The search kit (verifier/search/): the key-width dispatcher, the walk-back and its look-up in a
// stored layer, the hash set, the memory margin and the limit guard, each against its written
// contract; and the drivers' handling of the options they are given (the listener honoured by the
// light driver, refused by the distributed one).

#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstdint>
#include <optional>
#include <random>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "geometry/ShapeMap.h"
#include "geometry/ShapeParser.h"
#include "planner/ConstructionOrder.h"
#include "planner/PartialOrder.h"
#include "tests/CliRunner.h"
#include "tests/RandomDesign.h"
#include "verifier/CompactSearch.h"
#include "verifier/DesignMasks.h"
#include "verifier/DesignSymmetry.h"
#include "verifier/DistributedSearch.h"
#include "verifier/Explorer.h"
#include "verifier/LayeredSearch.h"
#include "verifier/RuleSet.h"
#include "verifier/SearchListener.h"
#include "verifier/StructureModel.h"
#include "verifier/SymmetricModel.h"
#include "verifier/ThreadTeam.h"
#include "verifier/search/HashSet.h"
#include "verifier/search/KeyWidth.h"
#include "verifier/search/LimitGuard.h"
#include "verifier/search/MemoryMargin.h"
#include "verifier/search/SortedRuns.h"
#include "verifier/search/WalkBack.h"
#include "verifier/search/WorkClaims.h"

using namespace cairn::verifier;
using cairn::test::sourcePath;

namespace {

// ---- the key-width dispatcher ---------------------------------------------------------------

std::size_t widthFor(std::size_t words) {
  return search::withKeyWidth(words, 0, 1, [](auto width) { return decltype(width)::value; });
}

TEST_CASE("withKeyWidth takes the smallest supported width that holds the words") {
  CHECK(widthFor(1) == 1);
  CHECK(widthFor(2) == 2);
  // Three words (designs of 129-192 cells) run at three, in every driver.
  CHECK(widthFor(3) == 3);
  CHECK(widthFor(4) == 4);
  CHECK(widthFor(5) == 8);
  CHECK(widthFor(16) == 16);
  CHECK(widthFor(33) == 64);
  CHECK(widthFor(64) == 64);
}

TEST_CASE("withKeyWidth refuses a key beyond its widest with the one message") {
  const auto wide = [] { return search::withKeyWidth(65, 3, 9000, [](auto w) { return w(); }); };
  CHECK_THROWS_MATCHES(wide(), search::KeyTooWide,
                       Catch::Message("the rule set's protocol state (3 bytes) on a design of "
                                      "9000 cells needs keys wider than the verifier's 512 bytes"));
  CHECK_THROWS_AS(wide(), std::length_error);
  // A driver that instantiates fewer widths says so through Max.
  CHECK(search::fitsKeyWidth<16>(16));
  CHECK_FALSE(search::fitsKeyWidth<16>(17));
  CHECK_THROWS_AS(search::withKeyWidth<16>(17, 0, 1, [](auto w) { return w(); }),
                  search::KeyTooWide);
  // Three is a width of drivers that reach four, not of narrower ones.
  CHECK(search::withKeyWidth<4>(3, 0, 1, [](auto w) { return w(); }) == 3);
  CHECK_THROWS_AS(search::withKeyWidth<2>(3, 0, 1, [](auto w) { return w(); }), search::KeyTooWide);
}

// What withExactKeyWidth<Max> ran: the width it dispatched to, or 0 for the widening fallback.
template <std::size_t Max>
std::size_t exactWidthFor(std::size_t words) {
  return search::withExactKeyWidth<Max>(
      words, [](auto width) { return decltype(width)::value; }, [] { return std::size_t{0}; });
}

TEST_CASE("withExactKeyWidth runs a supported width itself and widens every other one") {
  CHECK(exactWidthFor<8>(1) == 1);
  CHECK(exactWidthFor<8>(2) == 2);
  CHECK(exactWidthFor<8>(3) == 3);
  CHECK(exactWidthFor<8>(4) == 4);
  CHECK(exactWidthFor<8>(8) == 8);
  CHECK(exactWidthFor<2>(3) == 0);
  // Between two supported widths, beyond the widest, and none at all: the fallback.
  CHECK(exactWidthFor<8>(6) == 0);
  CHECK(exactWidthFor<8>(5) == 0);
  CHECK(exactWidthFor<8>(7) == 0);
  CHECK(exactWidthFor<8>(16) == 0);
  CHECK(exactWidthFor<8>(0) == 0);
  CHECK(exactWidthFor<64>(16) == 16);
  CHECK(exactWidthFor<64>(65) == 0);
}

// ---- the walk-back --------------------------------------------------------------------------

// Keys 0 | 16, 17 | 32, 33 (a key's projection is key >> 4). Successors of k: k + 16 and
// (k & ~1) + 17. The model's candidate predecessors of k: a decoy the layers never hold, then
// k - 16.
struct ToyModel {
  using Key = std::array<Word, 1>;
  template <class F>
  void predecessors(const Key& k, F&& f) const {
    if (f(Key{99})) return;
    if (k[0] >= 16) f(Key{k[0] - 16});
  }
  template <class F>
  int expand(const Key& k, bool, F&& f) const {
    f(Key{k[0] + 16});
    f(Key{(k[0] & ~Word{1}) + 17});
    return 0;
  }
};

struct ToyLayers {
  using Key = ToyModel::Key;
  std::vector<std::vector<Key>> layers = {
      std::vector<Key>{Key{0}}, std::vector<Key>{Key{16}, Key{17}},
      std::vector<Key>{Key{32}, Key{33}}};
  int lookups = 0;
  std::span<const ToyModel::Key> operator()(std::size_t j, const ToyModel::Key& c) {
    ++lookups;
    const auto& l = layers[j];
    auto lo = l.begin();
    while (lo != l.end() && ((*lo)[0] >> 4) < (c[0] >> 4)) ++lo;
    auto hi = lo;
    while (hi != l.end() && ((*hi)[0] >> 4) == (c[0] >> 4)) ++hi;
    return {lo, hi};
  }
};

TEST_CASE("walkBack takes the first key, in key order, of the candidate's projection that leads on") {
  const ToyModel model;
  ToyLayers layers;
  std::vector<ToyModel::Key> path;
  REQUIRE(search::walkBack(model, ToyModel::Key{33}, 2, layers, path));
  // 17 is the candidate, but 16 (the same projection, first in key order) leads to 33 too.
  REQUIRE(path.size() == 3);
  CHECK(path[0][0] == 0);
  CHECK(path[1][0] == 16);
  CHECK(path[2][0] == 33);
}

TEST_CASE("predecessorIn reports the chosen candidate's position in the model's order") {
  const ToyModel model;
  ToyLayers layers;
  std::uint64_t index = 7;
  const auto p = search::predecessorIn(model, 1, ToyModel::Key{32}, layers, &index);
  REQUIRE(p);
  CHECK((*p)[0] == 16);
  CHECK(index == 1);  // the decoy was candidate 0
}

TEST_CASE("walkBack says so when a layer holds no predecessor") {
  const ToyModel model;
  ToyLayers layers;
  layers.layers[1] = std::vector<ToyModel::Key>{ToyModel::Key{48}};  // a layer that does not lead to layer 2
  std::vector<ToyModel::Key> path;
  CHECK_FALSE(search::walkBack(model, ToyModel::Key{33}, 2, layers, path));
}

// ---- the look-up in a stored layer ----------------------------------------------------------

// A key's projection is key >> 4. Three segments, never splitting a projection: 0x10 0x11 0x12 |
// 0x30 0x31 0x40 | 0x52. Projections 0, 2, 6 and beyond are not stored.
struct ToySegment {
  ToyModel::Key first;
  std::vector<ToyModel::Key> keys;
};

std::vector<ToySegment> toySegments() {
  using Key = ToyModel::Key;
  return {{Key{0x10}, {Key{0x10}, Key{0x11}, Key{0x12}}},
          {Key{0x30}, {Key{0x30}, Key{0x31}, Key{0x40}}},
          {Key{0x52}, {Key{0x52}}}};
}

std::vector<Word> storedOf(const std::vector<ToySegment>& segs, Word candidate,
                           std::vector<std::size_t>* decoded = nullptr) {
  const auto keys = search::storedKeysOf(
      segs, ToyModel::Key{candidate},
      [&](std::size_t i) -> const std::vector<ToyModel::Key>& {
        if (decoded) decoded->push_back(i);
        return segs[i].keys;
      },
      [](const ToyModel::Key& a, const ToyModel::Key& b) { return (a[0] >> 4) < (b[0] >> 4); });
  std::vector<Word> out;
  for (const auto& k : keys) out.push_back(k[0]);
  return out;
}

TEST_CASE("storedKeysOf takes the candidate's projection from the one segment that can hold it") {
  const auto segs = toySegments();
  // Any key of a projection finds all of them, whatever its own low bits.
  CHECK(storedOf(segs, 0x1f) == std::vector<Word>{0x10, 0x11, 0x12});
  CHECK(storedOf(segs, 0x10) == std::vector<Word>{0x10, 0x11, 0x12});
  // The first key of a segment: that segment, not the one before.
  CHECK(storedOf(segs, 0x35) == std::vector<Word>{0x30, 0x31});
  CHECK(storedOf(segs, 0x4a) == std::vector<Word>{0x40});  // inside a segment, not its first
  CHECK(storedOf(segs, 0x5f) == std::vector<Word>{0x52});  // the last segment
  // Projections the layer does not hold: before the first segment, between two, beyond all.
  CHECK(storedOf(segs, 0x01).empty());
  CHECK(storedOf(segs, 0x2a).empty());
  CHECK(storedOf(segs, 0x60).empty());
  CHECK(storedOf({}, 0x10).empty());
  // Exactly one segment is decoded per look-up (none before the first).
  std::vector<std::size_t> decoded;
  storedOf(segs, 0x40, &decoded);
  storedOf(segs, 0x01, &decoded);
  storedOf(segs, 0x2a, &decoded);
  CHECK(decoded == std::vector<std::size_t>{1, 0});
}

TEST_CASE("walkBack through storedKeysOf over segmented layers") {
  // The walk-back test's layers, each cut into one segment per projection.
  using Key = ToyModel::Key;
  const std::vector<std::vector<ToySegment>> layers = {
      {{Key{0}, {Key{0}}}}, {{Key{16}, {Key{16}, Key{17}}}}, {{Key{32}, {Key{32}, Key{33}}}}};
  const auto lookup = [&](std::size_t j, const Key& c) {
    return search::storedKeysOf(
        layers[j], c, [&](std::size_t i) -> const std::vector<Key>& { return layers[j][i].keys; },
        [](const Key& a, const Key& b) { return (a[0] >> 4) < (b[0] >> 4); });
  };
  std::vector<Key> path;
  REQUIRE(search::walkBack(ToyModel{}, Key{33}, 2, lookup, path));
  REQUIRE(path.size() == 3);
  CHECK(path[1][0] == 16);
}

// ---- the hash set ---------------------------------------------------------------------------

// A budget that records what it grants and refuses anything beyond `keptLimit` bytes in all.
struct RecordingBudget {
  std::size_t kept = 0, keptLimit = ~std::size_t{0};
  bool operator()(std::size_t bytes) {
    if (kept + bytes > keptLimit) return false;
    kept += bytes;
    return true;
  }
};

template <std::size_t K>
std::array<Word, K> wordKey(std::size_t i, std::size_t word) {
  std::array<Word, K> k{};
  k[word] = Word{i} * 0x100000001ull + 1;  // never zero, distinct for distinct i
  return k;
}

template <std::size_t K>
using Width = std::integral_constant<std::size_t, K>;

// A bucket of n random keys (never zero) of about n / 3 values, one word of each set, in runs of
// one to four equal keys: repeats next to each other and far apart, as the search's buckets hold.
template <std::size_t K>
std::vector<std::array<Word, K>> keysWithRepeats(std::mt19937_64& random, std::size_t n) {
  std::vector<std::array<Word, K>> keys;
  const std::size_t values = std::max<std::size_t>(1, n / 3);
  while (keys.size() < n) {
    std::array<Word, K> k{};
    k[random() % K] = random() % values + 1;
    const std::size_t run = 1 + random() % 4;
    for (std::size_t r = 0; r < run && keys.size() < n; ++r) keys.push_back(k);
  }
  return keys;
}

TEMPLATE_TEST_CASE("the hash set of word keys: insert, find, grow, drain, at every width", "",
                   Width<1>, Width<2>, Width<3>, Width<4>) {
  constexpr std::size_t K = TestType::value;
  using Traits = search::WordKeys<K>;
  using Key = typename Traits::Key;
  search::HashSet<Traits> set;
  RecordingBudget budget;
  REQUIRE(set.reset(64, budget));
  CHECK(budget.kept == 64 * sizeof(Key));
  // Keys of every word position, so that keys differing in one word only (the last one too)
  // must be told apart; far more than the 64 slots, so that the table grows several times.
  constexpr std::size_t kPerWord = 700;
  std::vector<Key> keys;
  for (std::size_t word = 0; word < K; ++word)
    for (std::size_t i = 0; i < kPerWord; ++i) keys.push_back(wordKey<K>(i, word));
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto f = set.insert(keys[i], Traits::hash(keys[i]), budget);
    REQUIRE(f);
    REQUIRE(f->fresh);
    REQUIRE(f->slot == keys[i]);
    REQUIRE(set.size() == i + 1);
    // At most half full after every insertion, and a power of two.
    REQUIRE(set.size() * 2 <= set.capacity());
    REQUIRE(std::has_single_bit(set.capacity()));
  }
  const std::size_t n = keys.size();
  CHECK(set.capacity() == std::bit_ceil(2 * n));
  // Every growth was into new storage: what the budget granted is exactly the slots.
  CHECK(budget.kept == set.capacity() * sizeof(Key));
  CHECK(set.memoryBytes() == budget.kept);
  for (const Key& k : keys) {
    REQUIRE(set.find(k, Traits::hash(k)) == std::optional<Key>(k));
    const auto again = set.insert(k, Traits::hash(k), budget);
    REQUIRE(again);
    REQUIRE_FALSE(again->fresh);
    REQUIRE(again->slot == k);
  }
  CHECK(set.size() == n);
  Key absent{};
  absent[K - 1] = 0xdeadbeef00000000ull;
  CHECK_FALSE(set.find(absent, Traits::hash(absent)));
  // insertAll of the keys again, and of duplicates of them, adds nothing.
  REQUIRE(set.insertAll(std::span<const Key>(keys), budget));
  CHECK(set.size() == n);

  std::vector<Key> out(n + 1);
  out.resize(static_cast<std::size_t>(set.drainInto(out.data()) - out.data()));
  CHECK(set.size() == 0);
  std::sort(out.begin(), out.end());
  std::vector<Key> sorted = keys;
  std::sort(sorted.begin(), sorted.end());
  CHECK(out == sorted);
  for (const Key& k : keys) REQUIRE_FALSE(set.find(k, Traits::hash(k)));

  // reset reuses the storage: a smaller table asks nothing, and starts empty.
  const std::size_t keptBefore = budget.kept;
  REQUIRE(set.insertAll(std::span<const Key>(keys.data(), 10), budget));
  REQUIRE(set.reset(64, budget));
  CHECK(budget.kept == keptBefore);
  CHECK(set.capacity() == 64);
  CHECK(set.size() == 0);
  for (const Key& k : keys) REQUIRE_FALSE(set.find(k, Traits::hash(k)));
  REQUIRE(set.insertAll(std::span<const Key>(keys.data(), 20), budget));
  CHECK(set.size() == 20);

  // Growing inside the storage it has: no more slots, only the buffer the keys are held in
  // while they are placed again, which the budget grants and memoryBytes() counts.
  REQUIRE(set.insertAll(std::span<const Key>(keys), budget));
  CHECK(set.size() == n);
  CHECK(set.capacity() == std::bit_ceil(2 * n));
  CHECK(budget.kept > keptBefore);
  CHECK(budget.kept - keptBefore <= n * sizeof(Key));
  CHECK(set.memoryBytes() == budget.kept);
  for (const Key& k : keys) REQUIRE(set.find(k, Traits::hash(k)) == std::optional<Key>(k));
  CHECK_FALSE(set.find(absent, Traits::hash(absent)));

  // insertAll alone, growing into new storage several times within one call, each key twice:
  // every key lands where find() looks for it after the last growth.
  search::HashSet<Traits> fresh;
  REQUIRE(fresh.reset(64, budget));
  std::vector<Key> twice;
  for (const Key& k : keys) twice.insert(twice.end(), {k, k});
  REQUIRE(fresh.insertAll(std::span<const Key>(twice), budget));
  CHECK(fresh.size() == n);
  CHECK(fresh.capacity() == std::bit_ceil(2 * n));
  for (const Key& k : keys) REQUIRE(fresh.find(k, Traits::hash(k)) == std::optional<Key>(k));
  CHECK_FALSE(fresh.find(absent, Traits::hash(absent)));
}

TEMPLATE_TEST_CASE("the hash set's insertAllInto writes what it adds, as a drain would give it",
                   "", Width<1>, Width<3>) {
  constexpr std::size_t K = TestType::value;
  using Traits = search::WordKeys<K>;
  using Key = typename Traits::Key;
  std::mt19937_64 random(7);
  // Buckets of random keys with many repeats (runs, and repeats far apart), some as large as
  // the table may grow, into new storage and into storage it has.
  search::HashSet<Traits> recording, draining;
  RecordingBudget budget;
  for (const std::size_t n : {0, 1, 63, 64, 65, 500, 3000, 20000, 40, 9000}) {
    const std::vector<Key> keys = keysWithRepeats<K>(random, n);
    REQUIRE(recording.reset(64, budget));
    REQUIRE(draining.reset(64, budget));
    std::vector<Key> added(n + 1);
    // In pieces, as the search hands a bucket's blocks over.
    Key* end = added.data();
    for (std::size_t from = 0; from < n; from += 1000) {
      const std::size_t m = std::min<std::size_t>(1000, n - from);
      end = recording.insertAllInto(std::span<const Key>(keys.data() + from, m), end, budget);
      REQUIRE(end != nullptr);
      REQUIRE(draining.insertAll(std::span<const Key>(keys.data() + from, m), budget));
    }
    added.resize(static_cast<std::size_t>(end - added.data()));
    // Every key once, in the order of its first occurrence.
    std::vector<Key> firsts;
    std::set<Key> seen;
    for (const Key& k : keys)
      if (seen.insert(k).second) firsts.push_back(k);
    INFO("n " << n);
    CHECK(added == firsts);
    CHECK(recording.size() == firsts.size());
    std::vector<Key> drained(draining.size() + 1);
    drained.resize(static_cast<std::size_t>(draining.drainInto(drained.data()) - drained.data()));
    std::sort(drained.begin(), drained.end());
    std::sort(firsts.begin(), firsts.end());
    CHECK(drained == firsts);
  }
  // The next reset() empties what insertAllInto left: nothing of the last bucket is found.
  REQUIRE(recording.reset(64, budget));
  CHECK(recording.size() == 0);
  Key one{};
  one[0] = 1;
  CHECK_FALSE(recording.find(one, Traits::hash(one)));
  // A growth the budget refuses: nullptr, and the keys before it written.
  search::HashSet<Traits> small;
  RecordingBudget tight;
  tight.keptLimit = 64 * sizeof(Key);
  REQUIRE(small.reset(64, tight));
  std::vector<Key> keys;
  for (std::size_t i = 0; i < 40; ++i) keys.push_back(wordKey<K>(i, K - 1));
  std::vector<Key> added(keys.size());
  CHECK(small.insertAllInto(std::span<const Key>(keys), added.data(), tight) == nullptr);
  CHECK(small.size() == 32);
  CHECK(std::equal(keys.begin(), keys.begin() + 32, added.begin()));
}

TEMPLATE_TEST_CASE("the hash set's lent slots are the caller's until the next reset", "", Width<1>,
                   Width<3>) {
  // The layered search sorts each bucket's distinct keys with the table's slots as the sort's
  // other array. Whatever is written there must be gone after reset(): the lending set, fed
  // buckets of random keys with garbage written over all its lent slots after each, must add
  // exactly what a set that never lends adds, at every capacity it is reset to (storage it has,
  // twice the slots, and new storage).
  constexpr std::size_t K = TestType::value;
  using Traits = search::WordKeys<K>;
  using Key = typename Traits::Key;
  std::mt19937_64 random(11);
  search::HashSet<Traits> lending;
  RecordingBudget budget;
  std::vector<Key> garbage;
  for (const std::size_t n : {1, 63, 64, 500, 3000, 20000, 40, 9000, 700, 20000, 5}) {
    const std::vector<Key> keys = keysWithRepeats<K>(random, n);
    const std::size_t slots = std::bit_ceil(std::max<std::size_t>(64, n));
    REQUIRE(lending.reset(2 * slots <= lending.storage() ? 2 * slots : slots, budget));
    CHECK(lending.size() == 0);
    // Nothing of the garbage is found before any key is added.
    for (const Key& g : garbage) CHECK_FALSE(lending.find(g, Traits::hash(g)));
    search::HashSet<Traits> never;
    REQUIRE(never.reset(slots, budget));
    std::vector<Key> added(n), expected(n);
    Key* end = lending.insertAllInto(std::span<const Key>(keys), added.data(), budget);
    Key* expectedEnd = never.insertAllInto(std::span<const Key>(keys), expected.data(), budget);
    REQUIRE(end != nullptr);
    REQUIRE(expectedEnd != nullptr);
    added.resize(static_cast<std::size_t>(end - added.data()));
    expected.resize(static_cast<std::size_t>(expectedEnd - expected.data()));
    INFO("n " << n);
    CHECK(added == expected);
    CHECK(lending.size() == expected.size());
    // Lent: at least as many slots as keys (the load limit), and the set empty.
    const std::span<Key> lent = lending.lendSlots();
    CHECK(lent.size() >= added.size());
    CHECK(lending.size() == 0);
    // Garbage over as many lent slots as the table may hold keys (all a sort of its keys may
    // write): keys of this bucket and the next, and others.
    garbage.clear();
    for (Key& slot : lent.first(lent.size() / 2)) {
      Key g{};
      // The bucket's values (keysWithRepeats takes about n / 3) and others.
      g[random() % K] = random() % (std::max<std::size_t>(1, n / 3) + 50) + 1;
      slot = g;
      if (garbage.size() < 256) garbage.push_back(g);
    }
  }
}

// An onAdd for insertAllInto that keeps what it is given, by value as the loop's copy is.
template <class Key>
struct AddedLog {
  std::vector<Key>* log;
  std::size_t calls = 0;
  void operator()(const Key& k) {
    log->push_back(k);
    ++calls;
  }
};

TEMPLATE_TEST_CASE("the hash set's insertAllInto hands each key it adds to onAdd, as it writes them",
                   "", Width<1>, Width<3>) {
  constexpr std::size_t K = TestType::value;
  using Traits = search::WordKeys<K>;
  using Key = typename Traits::Key;
  std::mt19937_64 random(11);
  search::HashSet<Traits> set;
  RecordingBudget budget;
  // Buckets that grow the table (into new storage, then into storage it has) and that do not.
  for (const std::size_t n : {0, 1, 64, 700, 20000, 50, 9000, 30000}) {
    std::vector<Key> keys;
    const std::size_t values = std::max<std::size_t>(1, n / 2);
    while (keys.size() < n) {
      Key k{};
      k[random() % K] = random() % values + 1;
      keys.push_back(k);
      if (random() % 3 == 0 && keys.size() < n) keys.push_back(keys[random() % keys.size()]);
    }
    REQUIRE(set.reset(64, budget));
    std::vector<Key> added(n + 1), logged;
    AddedLog<Key> log{&logged};
    key_coding::KeySpread<K> spread;
    Key* end = added.data();
    for (std::size_t from = 0; from < n; from += 512) {
      const std::size_t m = std::min<std::size_t>(512, n - from);
      end = set.insertAllInto(std::span<const Key>(keys.data() + from, m), end, budget, log);
      REQUIRE(end != nullptr);
    }
    // Again, gathering the spread of what it adds (only one-word keys have one).
    REQUIRE(set.reset(64, budget));
    Key* again = added.data();
    for (std::size_t from = 0; from < n; from += 512) {
      const std::size_t m = std::min<std::size_t>(512, n - from);
      again = set.insertAllInto(std::span<const Key>(keys.data() + from, m), again, budget, spread);
      REQUIRE(again != nullptr);
    }
    added.resize(static_cast<std::size_t>(end - added.data()));
    INFO("n " << n);
    CHECK(again == end);
    CHECK(logged == added);
    CHECK(log.calls == added.size());
    CHECK(set.size() == added.size());
    if constexpr (K == 1) {
      Word differ = 0;
      for (const Key& k : added) differ |= k[0] ^ added[0][0];
      CHECK(spread.bits() == differ);
    }
  }
  // A refused growth: onAdd has seen exactly the keys written before it.
  search::HashSet<Traits> small;
  RecordingBudget tight;
  tight.keptLimit = 64 * sizeof(Key);
  REQUIRE(small.reset(64, tight));
  std::vector<Key> keys;
  for (std::size_t i = 0; i < 40; ++i) keys.push_back(wordKey<K>(i, K - 1));
  std::vector<Key> added(keys.size()), logged;
  AddedLog<Key> log{&logged};
  CHECK(small.insertAllInto(std::span<const Key>(keys), added.data(), tight, log) == nullptr);
  CHECK(log.calls == 32);
  CHECK(std::equal(keys.begin(), keys.begin() + 32, logged.begin(), logged.end()));
}

TEST_CASE("countRuns gives each value of a monotone function the count one call a key gives") {
  std::mt19937_64 random(11);
  using Key = std::array<Word, 2>;
  // Sorted keys as a bucket holds them (leading bits shared, the rest random), of every size
  // near the edges of the galloping search, through the search's summary cell and through step
  // functions from one value for all keys to one a key.
  for (const std::size_t n : {0, 1, 2, 3, 4, 5, 7, 8, 9, 16, 17, 100, 1000, 5000}) {
    for (int round = 0; round < 6; ++round) {
      const int lead = 1 + static_cast<int>(random() % 63);
      const int spread = 1 + static_cast<int>(random() % lead);
      std::vector<Key> keys(n);
      for (Key& k : keys) {
        k[0] = (Word{1} << lead) | (random() & ((Word{1} << spread) - 1));
        k[1] = random();
      }
      std::sort(keys.begin(), keys.end());
      const Word step = Word{1} << (random() % 64);
      const auto cell = [](const Key& k) { return search::prefixCell(k.data(), 2, 7); };
      const auto stepOf = [&](const Key& k) { return k[0] / step; };
      const auto descending = [&](const Key& k) { return ~(k[0] / step); };
      const auto each = [&](const auto& f) {
        std::vector<std::pair<Word, std::size_t>> perKey, runs;
        for (const Key& k : keys) {
          if (perKey.empty() || perKey.back().first != f(k)) perKey.emplace_back(f(k), 0);
          ++perKey.back().second;
        }
        search::countRuns(std::span<const Key>(keys), f, [&](Word v, std::size_t m) {
          runs.emplace_back(v, m);
        });
        INFO("n " << n << " lead " << lead << " spread " << spread << " step " << step);
        CHECK(runs == perKey);
      };
      each(cell);
      each(stepOf);
      each(descending);
    }
  }
}

TEST_CASE("the hash set refuses a growth its budget refuses and stays as it was") {
  using Traits = search::WordKeys<2>;
  using Key = Traits::Key;
  search::HashSet<Traits> set;
  RecordingBudget budget;
  budget.keptLimit = 64 * sizeof(Key);  // the first table, no growth
  REQUIRE(set.reset(64, budget));
  std::vector<Key> keys;
  for (std::size_t i = 0; i < 40; ++i) keys.push_back(wordKey<2>(i, 1));
  for (std::size_t i = 0; i < 32; ++i) REQUIRE(set.insert(keys[i], Traits::hash(keys[i]), budget));
  // The 33rd would make it more than half full.
  CHECK_FALSE(set.insert(keys[32], Traits::hash(keys[32]), budget));
  CHECK_FALSE(set.insertAll(std::span<const Key>(keys), budget));
  CHECK(set.size() == 32);
  CHECK(set.capacity() == 64);
  for (std::size_t i = 0; i < 32; ++i) REQUIRE(set.find(keys[i], Traits::hash(keys[i])));
  CHECK_FALSE(set.find(keys[32], Traits::hash(keys[32])));
  // A key already present needs no room.
  CHECK(set.insert(keys[5], Traits::hash(keys[5]), budget));
  // A larger table is refused too, and the set is empty at its old size.
  CHECK_FALSE(set.reset(128, budget));
  CHECK(set.size() == 0);
  CHECK(set.capacity() == 64);
  for (std::size_t i = 0; i < 32; ++i) REQUIRE_FALSE(set.find(keys[i], Traits::hash(keys[i])));
}

TEST_CASE("the byte string set: ids in insertion order, bytes of every length, growth") {
  search::ByteStringSet set;
  std::vector<std::vector<std::uint8_t>> strings;
  // Lengths 0 to 40, and for each several strings, some the prefix of another.
  for (std::size_t len = 0; len <= 40; ++len)
    for (std::uint8_t v = 0; v < (len == 0 ? 1 : 60); ++v) strings.emplace_back(len, v);
  for (std::size_t i = 0; i < strings.size(); ++i) {
    const auto [id, fresh] = set.insert(strings[i]);
    REQUIRE(fresh);
    REQUIRE(id == i);
  }
  CHECK(set.size() == strings.size());
  CHECK(set.capacity() >= 4096);  // grown from its first 1024 slots
  std::size_t total = 0;
  for (std::size_t i = 0; i < strings.size(); ++i) {
    total += strings[i].size();
    REQUIRE(set.insert(strings[i]) == std::pair<std::uint32_t, bool>{std::uint32_t(i), false});
    REQUIRE(set.find(strings[i]) == std::optional<std::uint32_t>(std::uint32_t(i)));
    const auto b = set.bytesOf(static_cast<std::uint32_t>(i));
    REQUIRE(std::vector<std::uint8_t>(b.begin(), b.end()) == strings[i]);
  }
  CHECK(set.storedBytes() == total);
  CHECK_FALSE(set.find(std::vector<std::uint8_t>(41, 0)));
  CHECK_FALSE(set.find(std::vector<std::uint8_t>{1, 2, 3}));
  set.clear();
  CHECK(set.size() == 0);
  CHECK_FALSE(set.find(strings[5]));
  CHECK(set.insert(strings[5]) == std::pair<std::uint32_t, bool>{0, true});
}

// Byte strings under one hash: one home slot and one tag for all, so only the bytes decide.
struct CollidingBytes : search::ByteStrings {
  static std::uint64_t hash(Key) { return 0x1234; }
  std::uint64_t hashOfSlot(Slot) const { return 0x1234; }
};

TEST_CASE("the byte string set tells apart strings whose hashes and tags collide") {
  search::HashSet<CollidingBytes> set;
  // Prefixes of one another, told apart by their length alone, then strings that differ in
  // their first byte only; enough of them to make the table grow.
  std::vector<std::vector<std::uint8_t>> strings;
  for (std::size_t len = 0; len < 12; ++len) strings.emplace_back(len, 7);
  for (std::size_t v = 0; v < 1500; ++v)
    strings.push_back({std::uint8_t(v), std::uint8_t(v >> 8), 2, 3, 4, 5, 6, 7, 8});
  for (std::size_t i = 0; i < strings.size(); ++i) {
    const auto f = set.insert(strings[i], 0x1234);
    REQUIRE(f);
    REQUIRE(f->fresh);
    REQUIRE(f->slot == i + 1);
  }
  CHECK(set.capacity() > 1024);
  for (std::size_t i = 0; i < strings.size(); ++i) {
    const auto f = set.insert(strings[i], 0x1234);
    REQUIRE(f);
    REQUIRE_FALSE(f->fresh);
    REQUIRE(f->slot == i + 1);
    REQUIRE(set.find(strings[i], 0x1234) == std::optional<std::uint32_t>(std::uint32_t(i + 1)));
  }
  CHECK_FALSE(set.find(std::vector<std::uint8_t>(12, 7), 0x1234));

  // Real hashes that share their tag (the low byte) but not their homes.
  search::ByteStringSet tagged;
  std::vector<std::vector<std::uint8_t>> same;
  for (std::uint32_t i = 0; same.size() < 3000; ++i) {
    std::vector<std::uint8_t> b{std::uint8_t(i), std::uint8_t(i >> 8), std::uint8_t(i >> 16)};
    if ((search::ByteStringSet::hashOf(b) & 0xff) == 0x5a) same.push_back(std::move(b));
  }
  for (std::size_t i = 0; i < same.size(); ++i)
    REQUIRE(tagged.insert(same[i]) == std::pair<std::uint32_t, bool>{std::uint32_t(i), true});
  for (std::size_t i = 0; i < same.size(); ++i)
    REQUIRE(tagged.find(same[i]) == std::optional<std::uint32_t>(std::uint32_t(i)));
}

// ---- the memory margin ----------------------------------------------------------------------

TEST_CASE("the memory margin is a 32nd of the limit, at most 4 MB") {
  CHECK(search::memoryMarginBytes(std::uint64_t{64} << 20) == std::uint64_t{2} << 20);
  CHECK(search::memoryMarginBytes(std::uint64_t{1} << 30) == std::uint64_t{4} << 20);
  CHECK(search::memoryStopBytes(std::uint64_t{64} << 20) == std::uint64_t{62} << 20);
  CHECK_FALSE(search::nearMemoryLimit(0));  // no limit
  CHECK_FALSE(search::nearMemoryLimit(std::uint64_t{1} << 50));
  if (residentBytes() != 0) {
    CHECK(search::nearMemoryLimit(std::uint64_t{1} << 20));  // this process holds more than 1 MB
    // Headroom about to be allocated counts against the limit.
    const std::uint64_t huge = std::uint64_t{1} << 50;
    CHECK(search::nearMemoryLimit(huge, search::memoryStopBytes(huge) - (std::uint64_t{1} << 20)));
  }
}

// ---- the limit guard ------------------------------------------------------------------------

TEST_CASE("the limit guard's clock: an interruption before the time limit") {
  SearchLimits limits;
  search::LimitGuard guard(limits);
  CHECK(guard.clock() == Limit::None);
  limits.timeLimitSeconds = 1e-6;
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  CHECK(guard.clock() == Limit::Time);
  std::atomic<bool> cancel{true};
  limits.cancel = &cancel;
  CHECK(guard.clock() == Limit::Interrupted);
  limits.maxStates = 10;
  CHECK_FALSE(guard.overStates(10));
  CHECK(guard.overStates(11));
}

TEST_CASE("the limit guard paces progress and builds no report without a callback") {
  SearchLimits limits;
  search::LimitGuard guard(limits);
  int built = 0;
  guard.progress([&] {
    ++built;
    return SearchProgress{};
  });
  CHECK(built == 0);
  int calls = 0;
  limits.progress = [&](const SearchProgress& p) {
    ++calls;
    CHECK(p.layer == 3);
  };
  limits.progressDelay = 0;
  limits.progressInterval = 3600;
  for (int i = 0; i < 3; ++i) guard.progress([] { return SearchProgress{3, 0, 0, 0, {}}; });
  CHECK(calls == 1);
}

// ---- the drivers and the listener -----------------------------------------------------------

struct CountingListener final : SearchListener {
  unsigned threads = 0;
  std::uint64_t states = 0, layers = 0;
  void start(unsigned t) override { threads = t; }
  void onState(unsigned, std::span<const Word>, const StateCheck&) override { ++states; }
  void onLayerEnd(std::size_t, const SearchStats&) override { ++layers; }
};

TEST_CASE("the light driver calls the listener as the layered search does") {
  const auto design = cairn::geometry::readShapeFile(sourcePath("shapes/paper/square-05.shape"));
  for (const char* name : {"row", "adjacent"}) {
    INFO(name);
    const auto rules = ruleSetNamed(name).make(design, "");
    CountingListener a, b;
    SearchOptions o;
    o.threads = 1;
    o.exploreAll = true;
    o.listener = &a;
    const Verification layered = explore(design, *rules, name, o);
    o.listener = &b;
    const Verification light = exploreCompact(design, *rules, name, o);
    CHECK(b.threads == 1);
    CHECK(a.states == layered.stats.protocolStates);
    CHECK(b.states == light.stats.protocolStates);
    CHECK(a.states == b.states);
    CHECK(a.layers == layered.stats.layers);
    CHECK(b.layers == light.stats.layers);
  }
}

TEST_CASE("the distributed search refuses a listener with a message") {
  const auto design = cairn::geometry::readShapeFile(sourcePath("shapes/paper/square-05.shape"));
  const auto rules = ruleSetNamed("row").make(design, "");
  CountingListener l;
  SearchOptions o;
  o.listener = &l;
  CHECK_THROWS_MATCHES(exploreDistributed(design, *rules, "row", o, DistributedOptions{}),
                       std::invalid_argument,
                       Catch::Message("the distributed search calls no SearchListener: use the "
                                      "layered search (explore) for one"));
  CHECK(l.states == 0);
}

// ---- three-word keys in every driver --------------------------------------------------------

// Designs of 129-192 cells get three-word keys in every driver (withKeyWidth). The reference is
// the layered search instantiated with four-word keys, the width every driver but the plain
// explorer gave them before: each driver must count what it counts and name its counterexample.

using cairn::geometry::Cell;
using cairn::geometry::ShapeMap;

// A 1 x 151 bar and a 2 x 65 strip with the marker in the middle of the bottom row, so that the
// mirror x -> -x maps each onto itself about the marker (the symmetric search has a group).
ShapeMap centredStrip(int rows, int half) {
  std::vector<Cell> cells;
  for (int y = 0; y < rows; ++y)
    for (int x = -half; x <= half; ++x) cells.push_back({x, y});
  return ShapeMap(cells);
}

// The attachments along a path of keys from the marker: the cell each step adds.
template <class Key>
std::vector<Cell> traceOf(const ShapeMap& d, const std::vector<Key>& path) {
  std::vector<Cell> trace;
  for (std::size_t i = 1; i < path.size(); ++i)
    for (std::size_t w = 0; w < path[i].size(); ++w)
      if (const Word added = path[i][w] & ~path[i - 1][w]; added != 0)
        trace.push_back(d.cells()[w * 64 + static_cast<std::size_t>(std::countr_zero(added))]);
  return trace;
}

// Which cells precede which over every structure a search checks (PartialOrder's relation:
// a precedes b iff no structure holds b without a), from the listener's keys.
class PrecedenceListener : public SearchListener {
 public:
  PrecedenceListener(std::size_t cells, std::size_t words)
      : cells_(cells), words_(words), heldWithout_(cells, std::vector<Word>(words, 0)) {}
  void onState(unsigned, std::span<const Word> key, const StateCheck&) override {
    for (std::size_t a = 0; a < cells_; ++a)
      if ((key[a >> 6] >> (a & 63) & 1u) == 0)
        for (std::size_t w = 0; w < words_; ++w) heldWithout_[a][w] |= key[w];
  }
  std::vector<std::pair<std::size_t, std::size_t>> precedes() const {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    for (std::size_t a = 0; a < cells_; ++a)
      for (std::size_t b = 0; b < cells_; ++b)
        if (a != b && (heldWithout_[a][b >> 6] >> (b & 63) & 1u) == 0) out.emplace_back(a, b);
    return out;
  }

 private:
  std::size_t cells_, words_;
  std::vector<std::vector<Word>> heldWithout_;  // per a: every cell of a structure without a
};

void checkSameCounts(const SearchStats& got, const SearchStats& ref) {
  CHECK(got.states == ref.states);
  CHECK(got.protocolStates == ref.protocolStates);
  CHECK(got.transitions == ref.transitions);
  CHECK(got.violations == ref.violations);
  CHECK(got.layerStates == ref.layerStates);
  CHECK(got.layers == ref.layers);
  CHECK(got.counterexampleLayer == ref.counterexampleLayer);
  CHECK(got.counterexampleViolations == ref.counterexampleViolations);
}

TEST_CASE("every driver counts three-word keys as the search on four-word keys does") {
  struct Case {
    ShapeMap design;
    const char* rules;
    bool exploreAll;  // false: up to the counterexample
  };
  // The strip under `adjacent` has a blocked site a few layers in; the rest are correct. (alg1
  // and `adjacent` reach millions of states on the whole strip, so it is left to `row`.)
  const ShapeMap bar = centredStrip(1, 75), strip = centredStrip(2, 32);
  const std::vector<Case> cases = {{bar, "adjacent", true},
                                   {bar, "row", true},
                                   {bar, "alg1", true},
                                   {strip, "row", true},
                                   {strip, "adjacent", false}};
  for (const Case& c : cases) {
    const ShapeMap& d = c.design;
    INFO(d.size() << " cells, " << c.rules);
    REQUIRE(paddedWordsFor(d.size()) == 3);
    const RuleSetInfo& info = ruleSetNamed(c.rules);
    const auto rules = info.make(d, "");
    REQUIRE(StructureModel<1>::keyWordsFor(d.size(), rules->protocolBytes()) == 3);
    SearchOptions o;
    o.threads = 1;
    o.exploreAll = c.exploreAll;
    const DesignMasks masks(d);

    const StructureModel<4> wide(masks, *rules);
    PrecedenceListener order(d.size(), masks.words());
    SearchOptions withOrder = o;
    withOrder.listener = &order;
    LayeredSearch<StructureModel<4>> reference(wide, withOrder);
    const SearchStats ref = reference.run();
    REQUIRE(ref.limit == Limit::None);
    const Verdict verdict = reference.path().empty() ? Verdict::Correct : Verdict::Counterexample;
    CHECK(verdict == (c.exploreAll ? Verdict::Correct : Verdict::Counterexample));
    const std::vector<Cell> trace = traceOf(d, reference.path());

    const auto checkDriver = [&](const char* driver, const Verification& v) {
      INFO(driver);
      CHECK(v.verdict == verdict);
      checkSameCounts(v.stats, ref);
      if (verdict == Verdict::Counterexample) {
        REQUIRE(v.counterexample);
        CHECK(v.counterexample->trace == trace);
      }
    };
    checkDriver("layered", explore(d, *rules, c.rules, o));
    checkDriver("compact", exploreCompact(d, *rules, c.rules, o));
    checkDriver("distributed", exploreDistributed(d, *rules, c.rules, o, DistributedOptions{}));

    // The symmetric search: the unreduced counts in stats, the explored ones beside them, as
    // the same reduction on four-word keys explores them.
    const DesignSymmetry symmetry = symmetryFor(d, info, "", *rules);
    REQUIRE(symmetry.order() > 1);
    const Verification sym = exploreSymmetric(d, *rules, c.rules, o, symmetry);
    {
      INFO("symmetric");
      CHECK(sym.verdict == verdict);
      CHECK(sym.stats.states == ref.states);
      CHECK(sym.stats.transitions == ref.transitions);
      CHECK(sym.stats.violations == ref.violations);
      CHECK(sym.stats.layerStates == ref.layerStates);
      const SymmetricModel<4> reduced(masks, *rules, symmetry);
      LayeredSearch<SymmetricModel<4>> symRef(reduced, o);
      const SearchStats explored = symRef.run();
      REQUIRE(sym.symmetry);
      CHECK(sym.symmetry->states == explored.states);
      CHECK(sym.symmetry->transitions == explored.transitions);
      CHECK(sym.symmetry->layerStates == explored.layerStates);
      CHECK(sym.symmetry->states < ref.states);
    }

    if (c.exploreAll) {
      // The partial order enumerates the same structures and reads its relation off them.
      cairn::planner::PartialOrderOptions po;
      po.threads = 1;
      const cairn::planner::PartialOrder p = cairn::planner::computePartialOrder(d, *rules, po);
      INFO("partial order");
      CHECK(p.complete);
      CHECK(p.states == ref.states);
      CHECK(p.layers == ref.layers);
      CHECK(p.precedes == order.precedes());
    }
  }
}

TEST_CASE("the schedule search on a three-word design meets its lower bound") {
  // Two robots build the centred bar from both ends at once: 75 rounds, every intermediate
  // structure checked for blocked and trapped sites on three-word cell sets.
  const ShapeMap bar = centredStrip(1, 75);
  REQUIRE(paddedWordsFor(bar.size()) == 3);
  const auto rules = ruleSetNamed("adjacent").make(bar, "");
  cairn::planner::ScheduleOptions o;
  o.robots = 2;
  const cairn::planner::Schedule s = cairn::planner::scheduleRounds(bar, *rules, "adjacent", o);
  CHECK(s.complete);
  CHECK(s.optimal);
  CHECK(s.lowerBound == 75);
  CHECK(s.rounds.size() == 75);
  CHECK(cairn::planner::checkSchedule(bar, *rules, 2, s.rounds) == "");
}

}  // namespace

TEST_CASE("a thread team runs each phase once on each thread, spinning or asleep between") {
  // Gaps between phases shorter than the team's spin (the workers catch the next phase while
  // spinning) and longer (they have gone to sleep), phases of no work and of some, and a phase
  // that throws: each thread runs each phase exactly once, and the error reaches the caller.
  for (unsigned size : {1u, 2u, 3u}) {
    INFO(size << " threads");
    cairn::verifier::ThreadTeam team(size);
    std::vector<std::atomic<int>> ran(size);
    int phases = 0;
    for (int i = 0; i < 60; ++i) {
      team.run([&](unsigned t) {
        ran[t].fetch_add(1);
        if (i % 3 == 1) std::this_thread::sleep_for(std::chrono::microseconds(50 * t));
      });
      ++phases;
      if (i % 10 == 9) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      for (unsigned t = 0; t < size; ++t) REQUIRE(ran[t].load() == phases);
    }
    CHECK_THROWS_WITH(team.run([&](unsigned t) {
      ran[t].fetch_add(1);
      if (t + 1 == size) throw std::runtime_error("phase failed");
    }),
                      "phase failed");
    ++phases;
    for (unsigned t = 0; t < size; ++t) CHECK(ran[t].load() == phases);
    team.run([&](unsigned t) { ran[t].fetch_add(1); });  // usable after an error
    for (unsigned t = 0; t < size; ++t) CHECK(ran[t].load() == phases + 1);
  }
}

TEST_CASE("work claims shrink to single units as a phase's work runs out") {
  using cairn::verifier::search::claimSize;
  using cairn::verifier::search::kClaimRounds;
  for (unsigned threads : {1u, 2u, 3u, 8u})
    for (std::size_t most : {1u, 2u, 4u, 16u}) {
      INFO(threads << " threads, at most " << most);
      std::size_t before = 1;
      for (std::size_t left = 0; left < 2000; ++left) {
        const std::size_t c = claimSize(left, threads, most);
        REQUIRE(c >= 1);
        REQUIRE(c <= most);
        REQUIRE(c >= before);  // non-decreasing in the work left
        if (left < kClaimRounds * threads) REQUIRE(c == 1);
        before = c;
      }
      CHECK(claimSize(1999, threads, most) == std::min<std::size_t>(most, 1999 / (4 * threads)));
    }
  // Threads taking turns over 1000 units with a shared counter: the claims cover every unit
  // once, and the last claims before the end are single units, so no thread is left with more
  // than one unit to do after another has run out.
  for (unsigned threads : {2u, 3u}) {
    const std::size_t units = 1000, most = 4;
    std::vector<int> taken(units, 0);
    std::vector<std::size_t> sizes;
    for (std::size_t next = 0; next < units;) {
      const std::size_t c = claimSize(units - next, threads, most);
      for (std::size_t i = next; i < std::min(units, next + c); ++i) ++taken[i];
      sizes.push_back(std::min(units, next + c) - next);
      next += c;
    }
    CHECK(std::count(taken.begin(), taken.end(), 1) == static_cast<std::ptrdiff_t>(units));
    REQUIRE(sizes.size() > kClaimRounds * threads);
    for (std::size_t i = sizes.size() - kClaimRounds * threads; i < sizes.size(); ++i)
      CHECK(sizes[i] == 1);
    CHECK(sizes.front() == most);
  }
}

// ---- the walk-back through layers not kept --------------------------------------------------

namespace {

// One search of `d` under `rule` keeping every gap-th layer for the walk-back: its path (whole
// keys, protocol state included) and counts.
struct GapRun {
  std::vector<std::vector<Word>> path;
  SearchStats stats;
};

GapRun runWithGap(const cairn::geometry::ShapeMap& d, const RuleSet& rules, SearchOptions o,
                  std::uint32_t gap) {
  o.storedLayerGap = gap;
  const DesignMasks masks(d);
  const std::size_t words = StructureModel<1>::keyWordsFor(d.size(), rules.protocolBytes());
  return search::withKeyWidth(words, rules.protocolBytes(), d.size(), [&](auto width) {
    constexpr std::size_t K = decltype(width)::value;
    const StructureModel<K> model(masks, rules);
    LayeredSearch<StructureModel<K>> search(model, o);
    GapRun r;
    r.stats = search.run();
    for (const auto& k : search.path()) r.path.emplace_back(k.begin(), k.end());
    return r;
  });
}

}  // namespace

TEST_CASE("counterexamples walked back through layers not kept equal those of every layer kept") {
  // Random designs (holes included) under the baselines, one-word keys and, under alg2, keys
  // with a protocol word beside the structure (several keys share a projection); threads 1 and
  // 2; stopping at the counterexample and exploring on after it. Every layer kept is the
  // reference; every other and every third layer kept must give the same path, key for key.
  std::mt19937 rng(2512);
  int deep = 0, protocol = 0;
  for (int i = 0; i < 14; ++i) {
    const cairn::geometry::ShapeMap d = cairn::test::randomDesign(rng, 9 + 2 * i);
    for (const char* rule : {"physical", "adjacent", "alg2"}) {
      const auto rules = ruleSetNamed(rule).make(d, "");
      for (const unsigned threads : {1u, 2u}) {
        INFO(d.size() << " cells, " << rule << ", " << threads << " threads");
        SearchOptions o;
        o.threads = threads;
        o.exploreAll = i % 3 == 2;
        const GapRun all = runWithGap(d, *rules, o, 1);
        if (all.path.empty()) continue;
        if (all.stats.counterexampleLayer >= 3) ++deep;
        if (rules->protocolBytes() != 0) ++protocol;
        for (const std::uint32_t gap : {2u, 3u}) {
          INFO("every " << gap << " layers kept");
          const GapRun sparse = runWithGap(d, *rules, o, gap);
          CHECK(sparse.path == all.path);
          CHECK(sparse.stats.states == all.stats.states);
          CHECK(sparse.stats.transitions == all.stats.transitions);
          CHECK(sparse.stats.counterexampleLayer == all.stats.counterexampleLayer);
          CHECK(sparse.stats.counterexampleViolations == all.stats.counterexampleViolations);
          // Exploring on, the layers are given back once the counterexample is walked back.
          if (o.exploreAll)
            CHECK(sparse.stats.storedLayerBytes == 0);
          else if (gap == 2 && all.stats.counterexampleLayer >= 2)
            CHECK(sparse.stats.storedLayerBytes < all.stats.storedLayerBytes);
        }
      }
    }
  }
  // Enough walk-backs cross a layer not kept, with and without protocol state.
  CHECK(deep >= 20);
  CHECK(protocol >= 10);
}

TEST_CASE("a symmetric search's counterexample through layers not kept is that of every layer") {
  // The reduced model's candidate predecessors are canonical projections, several of them the
  // same: the layer re-derived from them must still be exactly the stored one.
  int compared = 0;
  for (const char* file :
       {"shapes/squares-centre/square-05.shape", "shapes/squares-centre/square-07.shape",
        "shapes/adversarial/frame-closed.shape", "shapes/adversarial/nested-rings.shape"}) {
    const cairn::geometry::ShapeMap d = cairn::geometry::readShapeFile(sourcePath(file));
    for (const char* rule : {"physical", "adjacent", "alg2"}) {
      const RuleSetInfo& info = ruleSetNamed(rule);
      const auto rules = info.make(d, "");
      const DesignSymmetry symmetry = symmetryFor(d, info, "", *rules);
      if (symmetry.order() < 2) continue;
      INFO(file << ", " << rule);
      SearchOptions o;
      o.storedLayerGap = 1;
      const Verification all = exploreSymmetric(d, *rules, rule, o, symmetry);
      o.storedLayerGap = 2;
      const Verification sparse = exploreSymmetric(d, *rules, rule, o, symmetry);
      REQUIRE(all.counterexample.has_value() == sparse.counterexample.has_value());
      if (!all.counterexample) continue;
      ++compared;
      CHECK(sparse.counterexample->trace == all.counterexample->trace);
      CHECK(sparse.counterexample->structure == all.counterexample->structure);
    }
  }
  CHECK(compared >= 6);
}
