#pragma once
// The buckets of the layered search (verifier/LayeredSearch.h): ranges of the key order into
// which one layer's successors are sorted before deduplication, chosen from that layer's own
// sorted keys, so that each bucket's successors fit in the L2 cache and the threads that merge
// whole buckets finish together.
//
// Two tiers. First a summary cell of the key's projection (its first W words, word 0 most
// significant): its bit width and the M bits below the leading one, like a small floating-point
// number, so that the skewed distributions of partial structures (most of them empty in the top
// rows, or in the first word) still spread over many cells; a table maps each cell to its
// bucket, ranges of cells to one bucket. M shrinks as W grows, so that the table stays near 16 K
// entries. Where one cell holds many buckets' shares of the layer (the keys of a design that
// grows from a fixed corner share their leading bits: on an L of 171 cells one cell held 80 % of
// every layer), the cell becomes a split range. Its keys have their leading one in one place, so
// they are ordered by the 64 bits below it that the summary cell reads anyway (`rest`); they share
// these bits down to the first one in which the cell's first and last keys differ (7-18 bits on
// an L of 129 cells), and the bits from there index a small table of its own, whose entries are
// assigned buckets at the layer's quantiles the same way (and split again when one holds more
// than four shares). A key of a split range pays one masked 64-bit compare, a shift and one
// load from a table of at most 16 KB per level; keys of the other cells, the common case, one
// predictable branch.
//
// Contract:
//   - Ranges: bucketOf() is monotone: a < b in the key order implies bucketOf(a) <= bucketOf(b),
//     so buckets sorted one by one concatenate to a sorted layer. This holds for every key, in
//     the layer the buckets were built from or not.
//   - Projections: bucketOf() reads the first W words only (a key whose leading one is in the
//     projection's last word sees zeros below it, never the words after), so keys with one
//     projection share a bucket (the walk-back finds all keys of a projection in one stored
//     segment).
//   - Balance: of the layer the buckets were built from, a bucket holds about one share (keys /
//     wanted) plus the entry in which its end falls, an entry holding at most eight shares (a
//     summary cell) or four (an entry of a split range) unless the keys of one projection, which
//     are never split, keys that differ only below the 64 bits after their leading one, or the
//     split ranges' limits (kMaxNodes, kMaxSplitEntries) make it more. The successors, in
//     the next layer, follow the layer's distribution only as far as it predicts theirs (a
//     successor outside a split range's shared bits lands in its first or last entry).
//   - Determinism: the buckets are a function of the layer's keys and `wanted` alone.
//   - Threads: build() alone; bucketOf() from any number of threads between builds.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "verifier/PartialStructure.h"

namespace cairn::verifier::search {

inline unsigned mantissaBitsFor(std::size_t words) {
  return words <= 1 ? 8 : words <= 2 ? 7 : words <= 4 ? 6 : 5;
}
inline std::size_t prefixCellsFor(std::size_t words) {
  return (64 * words + 1) << mantissaBitsFor(words);
}
// The summary cell of a projection, monotone in the projection order, and in `rest` the
// projection's 64 bits below its leading one, left-aligned (zeros below the projection's end;
// zero for the zero projection). Two projections of one cell have their leading one in one
// place, so their order is the order of the bits below it: `rest` is monotone (not strictly)
// in the projection order within a cell, and a function of the projection alone.
// \pre words <= key.size(); mantissa == mantissaBitsFor(words)
inline std::uint32_t prefixCell(const Word* key, std::size_t words, unsigned mantissa, Word& rest) {
  for (std::size_t j = 0; j < words; ++j) {
    if (key[j] == 0) continue;
    const int lz = std::countl_zero(key[j]);
    rest = (key[j] << lz) << 1;
    if (j + 1 < words) rest |= key[j + 1] >> (63 - lz);
    const auto width = static_cast<std::uint32_t>((words - j - 1) * 64 + (64 - lz));
    return (width << mantissa) | static_cast<std::uint32_t>(rest >> (64 - mantissa));
  }
  rest = 0;
  return 0;
}
inline std::uint32_t prefixCell(const Word* key, std::size_t words, unsigned mantissa) {
  Word rest;
  return prefixCell(key, words, mantissa, rest);
}

template <std::size_t K>
class KeyBuckets {
 public:
  using Key = std::array<Word, K>;
  static constexpr std::size_t kMaxBuckets = 4096;

  // \pre 1 <= words <= K: the projection's words
  explicit KeyBuckets(std::size_t words)
      : w_(words), mantissa_(mantissaBitsFor(words)), cells_(prefixCellsFor(words)) {
    entries_.assign(cells_, 0);
  }

  std::size_t cells() const { return cells_; }
  std::uint32_t cellOf(const Key& k) const {
    Word rest;
    return cellOf(k, rest);
  }

  // Chooses about `wanted` buckets (at most that many, at most kMaxBuckets) for a layer of
  // `keys` keys in key order, histogram[c] of them in cell c, whose i-th key is keyAt(i).
  // \pre histogram.size() == cells(); its sum is keys; wanted >= 1
  template <class KeyAt>
  void build(std::span<const std::uint32_t> histogram, std::uint64_t keys, std::size_t wanted,
             KeyAt&& keyAt);

  std::uint32_t count() const { return buckets_; }
  // The ranges split below their summary cell at the last build: for statistics and tests.
  std::size_t splitRanges() const { return nodes_.size(); }

  std::uint32_t bucketOf(const Key& k) const {
    Word rest;
    const std::uint32_t v = entries_[cellOf(k, rest)];
    if (v < kSplit) [[likely]]
      return v;
    return splitBucket(v, rest);
  }
  // bucketOf(k), and in `same` the bits the look-up of k did not read: those below the
  // projection's leading one and the bits after it that its summary cell and, for a split cell,
  // the split ranges on k's way read, and the words after the projection. Every key that
  // differs from k in bits of `same` alone has k's bucket. A successor loop stages the
  // successors that add a bit of `same` to their parent's bucket without a look-up each.
  // \pre k's projection is not zero
  std::uint32_t bucketOf(const Key& k, Key& same) const {
    Word rest;
    std::uint32_t v = entries_[cellOf(k, rest)];
    unsigned read = K == 1 ? 8 : mantissa_;  // bits of `rest` read
    while (v >= kSplit) {
      const Node& n = nodes_[v - kSplit];
      read = std::max(read, std::min(64u, unsigned{n.shift} + 64u - n.drop));
      v = split_[nodeEntry(n, rest)];
    }
    // `rest` holds the L bits of word j below its leading one (at bit L), then the top 64 - L
    // bits of word j + 1, when the projection has one.
    std::size_t j = 0;
    if constexpr (K > 1)
      while (j + 1 < K && k[j] == 0) ++j;
    const auto lead = static_cast<unsigned>(63 - std::countl_zero(k[j]));
    const auto below = [](unsigned bits) { return bits == 0 ? Word{0} : ~Word{0} >> (64 - bits); };
    for (std::size_t i = 0; i < K; ++i) {
      if (i < j)
        same[i] = 0;
      else if (i == j)
        same[i] = read >= lead ? 0 : below(lead - read);
      else if (i == j + 1 && i < w_ && read > lead)
        same[i] = below(64 + lead - read);
      else
        same[i] = ~Word{0};
    }
    return v;
  }

 private:
  // Entries at or above kSplit name a split range (kSplit + its index in nodes_); below, a
  // bucket. Buckets and split ranges both stay below 2^15.
  static constexpr std::uint32_t kSplit = 0x8000;
  static constexpr std::size_t kMaxNodes = 64;
  // All split ranges' entries together, 16 KB: with the summary cells' table they stay in the
  // L1/L2 cache of the expand loop, which looks up every successor.
  static constexpr std::size_t kMaxSplitEntries = 8192;
  static_assert(kMaxBuckets < kSplit && kMaxNodes < kSplit);
  // A summary cell is split when it holds more than this many shares of the layer: below it,
  // one bucket of a few shares still fits in L2, and the common case keeps its one look-up. A
  // split range's own entries are split again above kNodeSplitShares.
  static constexpr double kCellSplitShares = 8;
  static constexpr double kNodeSplitShares = 4;

  // A split range: the layer's keys of one summary cell (or of one entry of a split range), all
  // sharing the bits [0, shift) of their `rest` (prefixCell), where shift is the first bit in
  // which the range's first and last keys' `rest` differ. Its entries are indexed by the next
  // `bits` bits of `rest`; a key whose shared bits are below the prefix takes the first entry,
  // one above it the last, so the look-up stays monotone for keys the layer did not hold.
  struct Node {
    Word prefix = 0;                   // the shared bits, zero elsewhere
    Word mask = 0;                     // ones on bits [0, shift)
    std::uint32_t table = 0;           // its entries: split_[table, table + 2^bits)
    std::uint8_t shift = 0, drop = 0;  // drop = 64 - bits
    std::uint16_t last = 0;            // 2^bits - 1
  };

  std::uint32_t cellOf(const Key& k, Word& rest) const {
    if constexpr (K == 1) return prefixCell(k.data(), 1, 8, rest);
    return prefixCell(k.data(), w_, mantissa_, rest);
  }
  // The index in split_ of the entry of node n for a key with this `rest`: one masked compare,
  // a shift and no branch the predictor has to learn.
  static std::size_t nodeEntry(const Node& n, Word rest) {
    const Word shared = rest & n.mask;
    const Word window = (rest << n.shift) >> n.drop;
    const Word at = shared < n.prefix ? 0 : shared > n.prefix ? n.last : window;
    return n.table + static_cast<std::size_t>(at);
  }
  std::uint32_t splitBucket(std::uint32_t v, Word rest) const {
    do v = split_[nodeEntry(nodes_[v - kSplit], rest)];
    while (v >= kSplit);
    return v;
  }
  Word restOf(const Key& k) const {
    Word rest;
    cellOf(k, rest);
    return rest;
  }
  template <class KeyAt>
  void assign(std::vector<std::uint16_t>& to, std::size_t table,
              const std::vector<std::uint32_t>& histogram, std::uint64_t acc, double splitAbove,
              KeyAt& keyAt);

  std::size_t w_;
  unsigned mantissa_;
  std::size_t cells_;
  std::vector<std::uint16_t> entries_;  // per summary cell
  std::vector<std::uint16_t> split_;    // each split range's entries
  std::vector<Node> nodes_;
  // The build's state: a bucket's share of the layer, the buckets wanted, the current bucket.
  double share_ = 1;
  std::size_t wanted_ = 1;
  std::uint32_t bucket_ = 0;
  std::uint32_t buckets_ = 1;
};

template <std::size_t K>
template <class KeyAt>
void KeyBuckets<K>::build(std::span<const std::uint32_t> histogram, std::uint64_t keys,
                          std::size_t wanted, KeyAt&& keyAt) {
  wanted_ = std::clamp<std::size_t>(wanted, 1, kMaxBuckets);
  share_ = static_cast<double>(keys) / static_cast<double>(wanted_);
  entries_.assign(cells_, 0);
  split_.clear();
  // assign() writes through a reference into split_ while nested calls grow it: it must never
  // reallocate (a copy of this object need not have kept the capacity).
  split_.reserve(kMaxSplitEntries);
  nodes_.clear();
  bucket_ = 0;
  assign(entries_, 0, std::vector<std::uint32_t>(histogram.begin(), histogram.end()), 0,
         kCellSplitShares, keyAt);
  buckets_ = bucket_ + 1;
}

// Bucket b ends where the layer's first (b + 1) shares end: after the entry in which that
// position falls. An entry of more than `splitAbove` shares whose keys differ in their `rest`
// becomes a split range, whose entries are assigned the same way from the same running count.
// (Keys of one cell that differ only below their first 64 bits after the leading one stay in one
// entry: the layer's crowded cells share far fewer bits than that.)
// \pre entries to[table, table + histogram.size()) in key order; the layer's keys of them start
//      at position acc
template <std::size_t K>
template <class KeyAt>
void KeyBuckets<K>::assign(std::vector<std::uint16_t>& to, std::size_t table,
                           const std::vector<std::uint32_t>& histogram, std::uint64_t acc,
                           double splitAbove, KeyAt& keyAt) {
  // Whether the running count has reached the current bucket's end, so that the next entry,
  // empty or not, moves it on.
  const auto due = [&] {
    return static_cast<double>(acc) >= share_ * (bucket_ + 1) && bucket_ + 1 < wanted_;
  };
  // Most entries of a layer are empty (a few hundred cells of 16 K hold keys): such an entry
  // only takes the current bucket unless one is due, and skips the tests below, which would
  // change nothing. They cost about half a million instructions a layer otherwise.
  bool moving = due();
  for (std::size_t e = 0; e < histogram.size(); ++e) {
    const std::uint64_t h = histogram[e];
    to[table + e] = static_cast<std::uint16_t>(bucket_);
    if (h == 0 && !moving) continue;
    if (static_cast<double>(h) > splitAbove * share_ && bucket_ + 1 < wanted_ &&
        nodes_.size() < kMaxNodes && split_.size() + 16 <= kMaxSplitEntries) {
      const Word first = restOf(keyAt(acc)), last = restOf(keyAt(acc + h - 1));
      if (first != last) {
        Node n;
        n.shift = static_cast<std::uint8_t>(std::countl_zero(first ^ last));
        n.mask = n.shift == 0 ? 0 : ~(~Word{0} >> n.shift);
        n.prefix = first & n.mask;
        // Enough entries that the range's boundaries (one per share) mostly fall between them,
        // within what is left of the split entries.
        const auto pieces = static_cast<std::uint64_t>(static_cast<double>(h) / share_) + 1;
        int bits = std::clamp(static_cast<int>(std::bit_width(pieces)) + 1, 4, 10);
        while ((std::size_t{1} << bits) > kMaxSplitEntries - split_.size()) --bits;
        n.drop = static_cast<std::uint8_t>(64 - bits);
        n.last = static_cast<std::uint16_t>((std::size_t{1} << bits) - 1);
        n.table = static_cast<std::uint32_t>(split_.size());
        // The range's keys per entry: entries are monotone along the range, so each entry's
        // keys end where a binary search finds the next entry's first, and the build reads
        // about (entries used) x log2(h) keys rather than all h.
        std::vector<std::uint32_t> sub(std::size_t{1} << bits, 0);
        for (std::uint64_t i = acc; i < acc + h;) {
          const std::size_t at = nodeEntry(n, restOf(keyAt(i)));
          std::uint64_t lo = i + 1, hi = acc + h;  // the entry's keys end in [lo, hi]
          while (lo < hi) {
            const std::uint64_t mid = lo + (hi - lo) / 2;
            if (nodeEntry(n, restOf(keyAt(mid))) == at)
              lo = mid + 1;
            else
              hi = mid;
          }
          sub[at - n.table] = static_cast<std::uint32_t>(lo - i);
          i = lo;
        }
        to[table + e] = static_cast<std::uint16_t>(kSplit + nodes_.size());
        nodes_.push_back(n);
        split_.resize(split_.size() + sub.size(), 0);  // within the reserve: `to` stays valid
        assign(split_, n.table, sub, acc, kNodeSplitShares, keyAt);
      }
    }
    acc += h;
    if (due()) ++bucket_;
    moving = due();
  }
}

}  // namespace cairn::verifier::search
