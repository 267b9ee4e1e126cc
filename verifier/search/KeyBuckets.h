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
// every layer), the cell becomes a split range: its keys share their bits down to the first bit
// in which the cell's first and last keys differ, and the bits from there index a table of its
// own, whose entries are assigned buckets at the layer's quantiles the same way (and split
// again when one holds more than two shares). A key of a split range pays a mask, two branch-free
// comparisons and one more look-up per level; keys of the other cells, the common case, one
// look-up.
//
// Contract:
//   - Ranges: bucketOf() is monotone: a < b in the key order implies bucketOf(a) <= bucketOf(b),
//     so buckets sorted one by one concatenate to a sorted layer. This holds for every key, in
//     the layer the buckets were built from or not.
//   - Projections: bucketOf() reads the first W words only, so keys with one projection share a
//     bucket (the walk-back finds all keys of a projection in one stored segment).
//   - Balance: of the layer the buckets were built from, a bucket holds about one share (keys /
//     wanted) plus the entry in which its end falls, an entry holding at most eight shares (a
//     summary cell) or two (an entry of a split range) unless the keys of one projection, which
//     are never split, or the split ranges' limit (kMaxNodes) make it more. The successors, in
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
// The summary cell of a projection; monotone in the projection order.
// \pre words <= key.size(); mantissa == mantissaBitsFor(words)
inline std::uint32_t prefixCell(const Word* key, std::size_t words, unsigned mantissa) {
  for (std::size_t j = 0; j < words; ++j) {
    if (key[j] == 0) continue;
    const int lz = std::countl_zero(key[j]);
    Word rest = (key[j] << lz) << 1;  // the bits below the leading one, left-aligned
    if (j + 1 < words) rest |= key[j + 1] >> (63 - lz);
    const auto width = static_cast<std::uint32_t>((words - j - 1) * 64 + (64 - lz));
    return (width << mantissa) | static_cast<std::uint32_t>(rest >> (64 - mantissa));
  }
  return 0;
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
    if constexpr (K == 1) return prefixCell(k.data(), 1, 8);
    return prefixCell(k.data(), w_, mantissa_);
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
    std::uint32_t v = entries_[cellOf(k)];
    while (v >= kSplit) v = entries_[nodeEntry(nodes_[v - kSplit], k)];
    return v;
  }

 private:
  // Entries at or above kSplit name a split range (kSplit + its index in nodes_); below, a
  // bucket. Buckets and split ranges both stay below 2^15.
  static constexpr std::uint32_t kSplit = 0x8000;
  static constexpr std::size_t kMaxNodes = 1024;
  static_assert(kMaxBuckets < kSplit && kMaxNodes < kSplit);
  // A summary cell is split when it holds more than this many shares of the layer: below it,
  // one bucket of a few shares still fits in L2, and the common case keeps its one look-up. A
  // split range's own entries are split again above kNodeSplitShares.
  static constexpr double kCellSplitShares = 8;
  static constexpr double kNodeSplitShares = 2;

  // A split range: the layer's keys of one summary cell (or of one entry of a split range), all
  // sharing their bits [0, d) of the projection (bit 0 the most significant of word 0), where d
  // is the first bit in which the range's first and last keys differ. Its entries are indexed
  // by the next `bits` bits; a key below the shared bits (in the key order) takes the first
  // entry, one above them the last, so the look-up stays monotone for keys the layer did not
  // hold.
  struct Node {
    Key prefix{};  // the shared bits, zero elsewhere
    Key mask{};    // ones on bits [0, d)
    Word nextMask = 0;  // ones when word + 1 is a projection word
    std::uint32_t table = 0;  // its entries: entries_[table, table + 2^bits)
    std::uint16_t word = 0, shift = 0;  // d = 64 * word + shift
    std::uint8_t bits = 0;
  };

  // The key order without branches: a < b.
  static bool lessNoBranch(const Key& a, const Key& b) {
    bool lt = false;
    for (std::size_t i = K; i-- > 0;) lt = (a[i] < b[i]) | ((a[i] == b[i]) & lt);
    return lt;
  }
  // The index in entries_ of key k's entry of node n.
  static std::size_t nodeEntry(const Node& n, const Key& k) {
    Key shared;
    for (std::size_t i = 0; i < K; ++i) shared[i] = k[i] & n.mask[i];
    const bool below = lessNoBranch(shared, n.prefix);
    const bool above = lessNoBranch(n.prefix, shared);
    const std::size_t next = n.word + std::size_t{1} < K ? n.word + std::size_t{1} : n.word;
    const Word window = ((k[n.word] << n.shift) | (((k[next] & n.nextMask) >> 1) >> (63 - n.shift))) >>
                        (64 - n.bits);
    const Word last = (Word{1} << n.bits) - 1;
    return n.table + static_cast<std::size_t>(below ? 0 : above ? last : window);
  }
  Key projection(const Key& k) const {
    Key p{};
    for (std::size_t i = 0; i < w_; ++i) p[i] = k[i];
    return p;
  }
  template <class KeyAt>
  void assign(std::size_t table, const std::vector<std::uint32_t>& histogram, std::uint64_t acc,
              double splitAbove, KeyAt& keyAt);

  std::size_t w_;
  unsigned mantissa_;
  std::size_t cells_;
  // [0, cells_): per summary cell; then each split range's entries.
  std::vector<std::uint16_t> entries_;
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
  nodes_.clear();
  bucket_ = 0;
  assign(0, std::vector<std::uint32_t>(histogram.begin(), histogram.end()), 0, kCellSplitShares,
         keyAt);
  buckets_ = bucket_ + 1;
}

// Bucket b ends where the layer's first (b + 1) shares end: after the entry in which that
// position falls. An entry of more than `splitAbove` shares whose keys differ in their projection
// becomes a split range, whose entries are assigned the same way from the same running count.
// \pre entries [table, table + histogram.size()) in key order; the layer's keys of them start at
//      position acc
template <std::size_t K>
template <class KeyAt>
void KeyBuckets<K>::assign(std::size_t table, const std::vector<std::uint32_t>& histogram,
                           std::uint64_t acc, double splitAbove, KeyAt& keyAt) {
  for (std::size_t e = 0; e < histogram.size(); ++e) {
    const std::uint64_t h = histogram[e];
    entries_[table + e] = static_cast<std::uint16_t>(bucket_);
    if (static_cast<double>(h) > splitAbove * share_ && bucket_ + 1 < wanted_ &&
        nodes_.size() < kMaxNodes) {
      const Key first = projection(keyAt(acc)), last = projection(keyAt(acc + h - 1));
      std::size_t d = 0;
      while (d < 64 * w_ && first[d / 64] == last[d / 64]) d += 64;
      if (d < 64 * w_) {
        d += static_cast<std::size_t>(std::countl_zero(first[d / 64] ^ last[d / 64]));
        Node n;
        n.word = static_cast<std::uint16_t>(d / 64);
        n.shift = static_cast<std::uint16_t>(d % 64);
        for (std::size_t i = 0; i < n.word; ++i) n.mask[i] = ~Word{0};
        if (n.shift != 0) n.mask[n.word] = ~(~Word{0} >> n.shift);
        for (std::size_t i = 0; i < K; ++i) n.prefix[i] = first[i] & n.mask[i];
        n.nextMask = n.word + std::size_t{1} < w_ ? ~Word{0} : 0;
        // Enough entries that the range's boundaries (one per share) mostly fall between them.
        const auto pieces = static_cast<std::uint64_t>(static_cast<double>(h) / share_) + 1;
        n.bits = static_cast<std::uint8_t>(std::clamp(static_cast<int>(std::bit_width(pieces)) + 2, 4, 12));
        n.table = static_cast<std::uint32_t>(entries_.size());
        // The range's keys per entry: entries are monotone along the range, so each entry's
        // keys end where a binary search finds the next entry's first, and the build reads
        // about (entries used) x log2(h) keys rather than all h.
        std::vector<std::uint32_t> sub(std::size_t{1} << n.bits, 0);
        for (std::uint64_t i = acc; i < acc + h;) {
          const std::size_t at = nodeEntry(n, keyAt(i));
          std::uint64_t lo = i + 1, hi = acc + h;  // the entry's keys end in [lo, hi]
          while (lo < hi) {
            const std::uint64_t mid = lo + (hi - lo) / 2;
            if (nodeEntry(n, keyAt(mid)) == at)
              lo = mid + 1;
            else
              hi = mid;
          }
          sub[at - n.table] = static_cast<std::uint32_t>(lo - i);
          i = lo;
        }
        entries_[table + e] = static_cast<std::uint16_t>(kSplit + nodes_.size());
        nodes_.push_back(n);
        entries_.resize(entries_.size() + sub.size(), 0);
        assign(n.table, sub, acc, kNodeSplitShares, keyAt);
      }
    }
    acc += h;
    if (static_cast<double>(acc) >= share_ * (bucket_ + 1) && bucket_ + 1 < wanted_) ++bucket_;
  }
}

}  // namespace cairn::verifier::search
