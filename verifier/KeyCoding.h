#pragma once
// The key order, its sort, and the delta encoding of a sorted run of search keys (std::array<Word, K>), shared by the layered
// search's compressed layers (verifier/LayeredSearch.h) and the distributed driver's stored
// layers, messages and checkpoints (verifier/DistributedSearch.cpp): per key, the index of the
// first word that differs from the previous key (omitted for one-word keys), the difference in
// that word as a varint, then the later words as varints. About 2 bytes a state on square designs.

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "verifier/PartialStructure.h"

namespace cairn::verifier::key_coding {

inline std::uint8_t* putVarint(std::uint8_t* out, Word v) {
  while (v >= 0x80) {
    *out++ = static_cast<std::uint8_t>(v | 0x80);
    v >>= 7;
  }
  *out++ = static_cast<std::uint8_t>(v);
  return out;
}

inline void appendVarint(std::vector<std::uint8_t>& out, Word v) {
  std::uint8_t buf[10];
  out.insert(out.end(), buf, putVarint(buf, v));
}

inline Word getVarint(const std::uint8_t*& p) {
  Word v = 0;
  for (int shift = 0;; shift += 7) {
    const std::uint8_t b = *p++;
    v |= static_cast<Word>(b & 0x7f) << shift;
    if ((b & 0x80) == 0) return v;
  }
}

// The most bytes encode() writes for n keys.
template <std::size_t K>
constexpr std::size_t maxEncodedBytes(std::size_t n) {
  return n * (1 + 10 * K);
}

// Writes the sorted `keys` from `out` on (room for maxEncodedBytes(keys.size()) bytes); returns
// the end of what it wrote.
template <std::size_t K>
std::uint8_t* encode(std::span<const std::array<Word, K>> keys, std::uint8_t* out) {
  std::array<Word, K> prev{};
  for (const auto& k : keys) {
    std::size_t d = 0;
    while (d + 1 < K && k[d] == prev[d]) ++d;
    if constexpr (K > 1) *out++ = static_cast<std::uint8_t>(d);
    out = putVarint(out, k[d] - prev[d]);
    for (std::size_t j = d + 1; j < K; ++j) out = putVarint(out, k[j]);
    prev = k;
  }
  return out;
}

// Reads `count` keys written by encode() from `p` (advanced past them) into `out`.
template <std::size_t K>
void decode(const std::uint8_t*& p, std::size_t count, std::array<Word, K>* out) {
  std::array<Word, K> prev{};
  for (std::size_t i = 0; i < count; ++i) {
    std::array<Word, K> k = prev;
    std::size_t d = 0;
    if constexpr (K > 1) d = *p++;
    k[d] = prev[d] + getVarint(p);
    for (std::size_t j = d + 1; j < K; ++j) k[j] = getVarint(p);
    out[i] = k;
    prev = k;
  }
}

// decode() for bytes that may be damaged (a checkpoint): reads nothing at or past `end`, and
// returns false when the keys end early, a varint is longer than a word, or a key names a word
// beyond K. The keys it returns need not be sorted: the caller checks what it relies on.
template <std::size_t K>
bool decodeChecked(const std::uint8_t*& p, const std::uint8_t* end, std::size_t count,
                   std::array<Word, K>* out) {
  const auto varint = [&](Word& v) {
    v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (p == end) return false;
      const std::uint8_t b = *p++;
      v |= static_cast<Word>(b & 0x7f) << shift;
      if ((b & 0x80) == 0) return true;
    }
    return false;
  };
  std::array<Word, K> prev{};
  for (std::size_t i = 0; i < count; ++i) {
    std::array<Word, K> k = prev;
    std::size_t d = 0;
    if constexpr (K > 1) {
      if (p == end) return false;
      d = *p++;
      if (d >= K) return false;
    }
    Word delta = 0;
    if (!varint(delta)) return false;
    k[d] = prev[d] + delta;
    for (std::size_t j = d + 1; j < K; ++j)
      if (!varint(k[j])) return false;
    out[i] = k;
    prev = k;
  }
  return true;
}

// The fewest bytes encode() writes for one key (a lower bound to check a stored count with).
template <std::size_t K>
constexpr std::size_t minEncodedBytes() {
  return K > 1 ? 2 : 1;
}

// Key order: word by word, word 0 most significant (std::array's operators go through memcmp).
template <std::size_t K>
bool keyLess(const std::array<Word, K>& a, const std::array<Word, K>& b) {
  for (std::size_t i = 0; i + 1 < K; ++i)
    if (a[i] != b[i]) return a[i] < b[i];
  return a[K - 1] < b[K - 1];
}

// The order and equality of the projections: the first w words of two keys.
template <std::size_t K>
bool structureLess(const std::array<Word, K>& a, const std::array<Word, K>& b, std::size_t w) {
  for (std::size_t i = 0; i < w; ++i)
    if (a[i] != b[i]) return a[i] < b[i];
  return false;
}
template <std::size_t K>
bool sameStructure(const std::array<Word, K>& a, const std::array<Word, K>& b, std::size_t w) {
  for (std::size_t i = 0; i < w; ++i)
    if (a[i] != b[i]) return false;
  return true;
}

// A hash of the whole key, for the engines' tables and filters.
template <std::size_t K>
Word hashOf(const std::array<Word, K>& k) {
  Word h = 0;
  for (std::size_t i = 0; i < K; ++i) h = (h ^ k[i]) * 0x9E3779B97F4A7C15ull;
  return h ^ (h >> 31);
}

namespace sort_detail {

// The 64 bits of key k from bit `top` of word j down (bit 63 of word j + 1 follows bit 0 of
// word j; zeros past the last word). Keys that agree on the words before j and on the bits of
// word j above `top` are ordered as their windows are, where their windows differ.
template <std::size_t K>
inline Word windowOf(const std::array<Word, K>& k, std::size_t j, int top) {
  Word w = k[j] << (63 - top);
  if (j + 1 < K && top < 63) w |= k[j + 1] >> (top + 1);
  return w;
}

// Where the n >= 1 keys of `keys`, which agree on their words before j0, first differ: the word
// (K when they are all equal) and the bits of it in which some key differs from the first.
struct Difference {
  std::size_t word;
  Word bits;
};
template <std::size_t K>
inline Difference firstDifference(const std::array<Word, K>* keys, std::size_t n, std::size_t j0) {
  for (std::size_t j = j0; j < K; ++j) {
    Word differ = 0;
    for (std::size_t i = 0; i < n; ++i) differ |= keys[i][j] ^ keys[0][j];
    if (differ != 0) return {j, differ};
  }
  return {K, 0};
}

// At most this many keys are sorted by ranks (below); more go through a counting pass first.
inline constexpr std::size_t kRankedKeys = 32;

// Writes the 2 <= n <= kRankedKeys keys of `from`, which agree on their words before j0, sorted
// to `to` (another array). Each key's window below the first bit in which the keys differ,
// with its index in the low six bits, is a distinct tag; a key's rank among the tags is its
// place. No branch depends on the keys' order (a comparison sort of a few keys mispredicts
// about every other comparison). Keys whose windows agree on the 58 bits above the index are
// ordered by a final insertion sort, which costs one comparison a key where there are none.
template <std::size_t K>
void rankSortInto(const std::array<Word, K>* from, std::array<Word, K>* to, std::size_t n,
                  std::size_t j0) {
  const auto [j, differ] = firstDifference<K>(from, n, j0);
  if (differ == 0) {  // all equal
    std::memcpy(to, from, n * sizeof(from[0]));
    return;
  }
  const int top = 63 - std::countl_zero(differ);
  Word tag[kRankedKeys];
  for (std::size_t i = 0; i < n; ++i) tag[i] = (windowOf<K>(from[i], j, top) & ~Word{63}) | i;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t rank = 0;
    for (std::size_t m = 0; m < n; ++m) rank += tag[m] < tag[i];
    to[rank] = from[i];
  }
  bool ties = false;
  for (std::size_t i = 1; i < n; ++i)
    ties |= (windowOf<K>(to[i], j, top) >> 6) == (windowOf<K>(to[i - 1], j, top) >> 6);
  if (!ties) return;
  for (std::size_t i = 1; i < n; ++i) {
    const std::array<Word, K> x = to[i];
    std::size_t m = i;
    for (; m > 0 && keyLess<K>(x, to[m - 1]); --m) to[m] = to[m - 1];
    to[m] = x;
  }
}

// Sorts the n >= 2 keys of `a`, which agree on their words before j0, into `a` when intoA, else
// into `b`; the other array is room (n keys each). See sortWide.
template <std::size_t K>
void sortWideInto(std::array<Word, K>* a, std::array<Word, K>* b, std::size_t n, bool intoA,
                  std::size_t j0, int depth) {
  using Key = std::array<Word, K>;
  if (n <= kRankedKeys) {
    if (intoA) {
      Key sorted[kRankedKeys];
      rankSortInto<K>(a, sorted, n, j0);
      std::memcpy(a, sorted, n * sizeof(Key));
    } else {
      rankSortInto<K>(a, b, n, j0);
    }
    return;
  }
  if (depth == 8) {
    std::sort(a, a + n, [](const Key& x, const Key& y) { return keyLess<K>(x, y); });
    if (!intoA) std::memcpy(b, a, n * sizeof(Key));
    return;
  }
  const auto [j, differ] = firstDifference<K>(a, n, j0);
  if (differ == 0) {  // all equal
    if (!intoA) std::memcpy(b, a, n * sizeof(Key));
    return;
  }
  const int bits = std::clamp(static_cast<int>(std::bit_width(n)), 3, 11);
  const int top = 63 - std::countl_zero(differ);
  const int lo = top >= bits - 1 ? top - (bits - 1) : 0;
  const Word digits = (Word{2} << (top - lo)) - 1;
  const std::size_t ranges = static_cast<std::size_t>(digits) + 1;
  std::array<std::uint32_t, 2049> start;  // only the first ranges + 1 are used
  std::fill(start.begin(), start.begin() + static_cast<std::ptrdiff_t>(ranges) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++start[((a[i][j] >> lo) & digits) + 1];
  for (std::size_t d = 1; d <= ranges; ++d) start[d] += start[d - 1];
  std::array<std::uint32_t, 2048> next;
  std::copy(start.begin(), start.begin() + static_cast<std::ptrdiff_t>(ranges), next.begin());
  for (std::size_t i = 0; i < n; ++i) b[next[(a[i][j] >> lo) & digits]++] = a[i];
  // Each range is now in b; its sorted keys go where this call's result goes.
  for (std::size_t d = 0; d < ranges; ++d) {
    const std::size_t s = start[d], m = start[d + 1] - s;
    if (m == 1 && intoA) a[s] = b[s];
    if (m > 1) sortWideInto<K>(b + s, a + s, m, !intoA, j, depth + 1);
  }
}

}  // namespace sort_detail

// Sorts the keys of [v, v + n), with [scratch, scratch + n) as room: one counting pass on the
// bits from the most significant bit in which the keys differ at all (the words before it and
// the bits above it are the same in every key), then each range of that digit sorted the same
// way, into the other array, so that no pass copies keys back; ranges of at most kRankedKeys
// keys are placed by their ranks. The digit is about as many bits wide as n has (at most 11):
// the keys of a bucket are partial structures that grow together, so a few bits below their
// first difference take only a few values, and a narrower digit left most keys in one range
// for seven or eight passes on the 171-cell L. Past a depth of eight passes the rest goes to
// std::sort, which bounds the stack. \pre n < 2^32
template <std::size_t K>
void sortWide(std::array<Word, K>* v, std::array<Word, K>* scratch, std::size_t n) {
  if (n > 1) sort_detail::sortWideInto<K>(v, scratch, n, true, 0, 0);
}

namespace sort_detail {

// The digits of the one-word sort: the lowest bit of each, and their common width.
struct DigitPlan {
  int passes = 0;
  int width = 0;
  std::array<int, 8> lowest{};  // 64 bits in digits of 8
};

// How many digits of `width` bits cover the ones of `bits` from the lowest up, each starting at
// the lowest one not yet covered (fewest digits: a greedy cover of points by intervals); their
// lowest bits in `lowest` when given room.
inline int coverDigits(Word bits, int width, int* lowest) {
  int passes = 0;
  while (bits != 0) {
    const int lo = std::countr_zero(bits);
    if (lowest != nullptr) lowest[passes] = lo;
    ++passes;
    bits = lo + width >= 64 ? 0 : bits & ~((Word{2} << (lo + width - 1)) - 1);
  }
  return passes;
}

// The fewest digits of at most `widest` bits that cover the bits in which keys differ, then the
// narrowest width that needs no more of them (smaller counts beside the keys). Runs of bits that
// no key changes are skipped: a bucket's keys are partial structures that grow together, and
// some rows between the lowest and the highest that differ are full, or empty, in all of them.
// \pre differ != 0; 8 <= widest <= 12
inline DigitPlan planDigits(Word differ, int widest) {
  DigitPlan plan;
  plan.width = widest;
  plan.passes = coverDigits(differ, widest, nullptr);
  while (plan.width > 1 && coverDigits(differ, plan.width - 1, nullptr) == plan.passes)
    --plan.width;
  coverDigits(differ, plan.width, plan.lowest.data());
  return plan;
}

// The least-significant-digit passes of the one-word sort, with P a constant so that the
// counting loop is unrolled. Returns the array that holds the result.
template <int P>
std::array<Word, 1>* radixPasses(std::array<Word, 1>* v, std::array<Word, 1>* buffer,
                                 std::size_t n, const DigitPlan& plan) {
  using Key = std::array<Word, 1>;
  const std::size_t radix = std::size_t{1} << plan.width;
  const Word mask = radix - 1;
  // P * radix is at most 5 * 4096: the digits are no wider than an even split of the span into
  // P (which covers it too), so 64 bits take at most 6 of 11 bits, 7 of 10 or 8 of 8.
  std::array<std::uint32_t, 5 * 4096> count;
  std::fill(count.begin(), count.begin() + static_cast<std::ptrdiff_t>(P * radix), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Word x = v[i][0];
    for (int p = 0; p < P; ++p) ++count[p * radix + ((x >> plan.lowest[p]) & mask)];
  }
  Key* from = v;
  Key* to = buffer;
  for (int p = 0; p < P; ++p) {
    std::uint32_t* c = count.data() + p * radix;
    std::uint32_t sum = 0;
    for (std::size_t d = 0; d < radix; ++d) {
      const std::uint32_t x = c[d];
      c[d] = sum;
      sum += x;
    }
    const int shift = plan.lowest[p];
    for (std::size_t i = 0; i < n; ++i) to[c[(from[i][0] >> shift) & mask]++] = from[i];
    std::swap(from, to);
  }
  return from;
}

}  // namespace sort_detail

// The bits in which keys differ, gathered one key at a time: for one-word keys, the bits that are
// set in some key and clear in another, which is where sortKeysIn() places its digits. A caller
// that has each key in hand anyway (the deduplication, as it adds a key) gathers them there and
// passes them to the sort, which then needs no pass of its own over the keys to find them.
// Empty for wider keys, whose sort finds its own differences range by range.
template <std::size_t K>
struct KeySpread {
  void operator()(const std::array<Word, K>&) {}
};
template <>
struct KeySpread<1> {
  Word any = 0, all = ~Word{0};
  void operator()(const std::array<Word, 1>& k) {
    any |= k[0];
    all &= k[0];
  }
  // The bits of the keys seen so far in which two of them differ (0 for fewer than two).
  Word bits() const { return any & ~all; }
};

namespace sort_detail {

// sortKeysIn() of one-word keys whose differing bits (KeySpread<1>::bits()) are `differ`.
inline std::array<Word, 1>* sortOneWord(std::array<Word, 1>* v, std::array<Word, 1>* buffer,
                                        std::size_t n, Word differ) {
  if (n < 64) {
    std::sort(v, v + n, keyLess<1>);
    return v;
  }
  if (differ == 0) return v;
  const int widest = std::clamp(static_cast<int>(std::bit_width(n)) - 1, 8, 12);
  const DigitPlan plan = planDigits(differ, widest);
  switch (plan.passes) {
    case 1: return radixPasses<1>(v, buffer, n, plan);
    case 2: return radixPasses<2>(v, buffer, n, plan);
    case 3: return radixPasses<3>(v, buffer, n, plan);
    case 4: return radixPasses<4>(v, buffer, n, plan);
    case 5: return radixPasses<5>(v, buffer, n, plan);
    case 6: return radixPasses<6>(v, buffer, n, plan);
    case 7: return radixPasses<7>(v, buffer, n, plan);
    default: return radixPasses<8>(v, buffer, n, plan);
  }
}

}  // namespace sort_detail

// Sorts the n keys of `v`, with `buffer` (room for n keys) as scratch, and returns the array
// that holds them sorted: `v`, or `buffer` when the one-word sort's last pass ended there (a
// copy back would be one more pass over the keys). One-word keys: least-significant-digit radix
// sort on the bits in which the keys differ at all (a bucket's keys share their leading bits),
// in digits of equal width, at most 12 bits (fewer for fewer keys, so that the counts stay small
// beside the keys), placed over those bits alone (sort_detail::planDigits): on the `row` 7 x 7
// square three or four passes instead of five or six of a byte each, and only the digits used
// are counted. Wider keys: sortWide, in `v`.
// The caller gathers the keys' spread (KeySpread). \pre `spread` has seen each of the n keys (in
// any order, repeats allowed) and no other key.
template <std::size_t K>
std::array<Word, K>* sortKeysIn(std::array<Word, K>* v, std::array<Word, K>* buffer,
                                std::size_t n, const KeySpread<K>& spread) {
  if (n >= (std::size_t{1} << 32)) {  // beyond the 32-bit counts below
    std::sort(v, v + n, keyLess<K>);
    return v;
  }
  if constexpr (K == 1) {
    return sort_detail::sortOneWord(v, buffer, n, spread.bits());
  } else {
    sortWide<K>(v, buffer, n);
    return v;
  }
}

// sortKeysIn() that gathers the spread itself, in a pass over the keys.
template <std::size_t K>
std::array<Word, K>* sortKeysIn(std::array<Word, K>* v, std::array<Word, K>* buffer,
                                std::size_t n) {
  KeySpread<K> spread;
  if constexpr (K == 1)
    for (std::size_t i = 0; i < n; ++i) spread(v[i]);
  return sortKeysIn<K>(v, buffer, n, spread);
}

// sortKeysIn() of a vector, its result in `v` (`buffer` is scratch).
template <std::size_t K>
void sortKeys(std::vector<std::array<Word, K>>& v, std::vector<std::array<Word, K>>& buffer) {
  // sortKeysIn() needs no scratch for more keys than its 32-bit counts take (std::sort then).
  if (v.size() < (std::size_t{1} << 32)) buffer.resize(v.size());
  const std::array<Word, K>* sorted = sortKeysIn<K>(v.data(), buffer.data(), v.size());
  if (sorted != v.data()) std::memcpy(v.data(), sorted, v.size() * sizeof(v[0]));
}

}  // namespace cairn::verifier::key_coding
