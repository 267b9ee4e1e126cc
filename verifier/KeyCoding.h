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

// Sorts the keys of [v, v + n), with [scratch, scratch + n) as room: one counting pass on the
// bits just below the most significant bit in which the keys differ at all (the words before it
// and the bits above it are the same in every key), then each range of that digit sorted the
// same way, down to ranges small enough for std::sort. The digit is narrower for fewer keys
// (about n / 8 ranges, at most 2048), so that a range's counting costs no more than its keys.
// A bucket of wide keys then needs far fewer comparisons than one sort of the whole. Past a depth
// of eight passes (keys that share long runs of bits) the rest goes to std::sort, which bounds
// the stack.
template <std::size_t K>
void sortWide(std::array<Word, K>* v, std::array<Word, K>* scratch, std::size_t n,
              int depth = 0) {
  using Key = std::array<Word, K>;
  // A lambda, not the function's address: std::sort then inlines the comparison.
  const auto less = [](const Key& a, const Key& b) { return keyLess<K>(a, b); };
  if (n < 64 || depth == 8) {
    std::sort(v, v + n, less);
    return;
  }
  std::size_t j = 0;
  Word differ = 0;
  for (; j < K; ++j) {
    for (std::size_t i = 0; i < n; ++i) differ |= v[i][j] ^ v[0][j];
    if (differ != 0) break;
  }
  if (differ == 0) return;  // all equal
  const int bits = std::clamp(static_cast<int>(std::bit_width(n)) - 4, 3, 11);
  const int top = 63 - std::countl_zero(differ);
  const int lo = top >= bits - 1 ? top - (bits - 1) : 0;
  const Word digits = (Word{2} << (top - lo)) - 1;
  const std::size_t ranges = static_cast<std::size_t>(digits) + 1;
  std::array<std::size_t, 2049> start;  // only the first ranges + 1 are used
  std::fill(start.begin(), start.begin() + static_cast<std::ptrdiff_t>(ranges) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++start[((v[i][j] >> lo) & digits) + 1];
  for (std::size_t d = 1; d <= ranges; ++d) start[d] += start[d - 1];
  std::array<std::size_t, 2048> next;
  std::copy(start.begin(), start.begin() + static_cast<std::ptrdiff_t>(ranges), next.begin());
  for (std::size_t i = 0; i < n; ++i) scratch[next[(v[i][j] >> lo) & digits]++] = v[i];
  // Each range is sorted where it now lies, with the same span of `v` as its room.
  for (std::size_t d = 0; d < ranges; ++d)
    if (start[d + 1] - start[d] > 1)
      sortWide<K>(scratch + start[d], v + start[d], start[d + 1] - start[d], depth + 1);
  std::memcpy(v, scratch, n * sizeof(Key));
}

// Sorts keys (`buffer` is scratch). One-word keys: least-significant-digit radix sort on the
// bytes in which the keys differ at all (a bucket's keys share their leading bits).
template <std::size_t K>
void sortKeys(std::vector<std::array<Word, K>>& v, std::vector<std::array<Word, K>>& buffer) {
  using Key = std::array<Word, K>;
  if constexpr (K == 1) {
    const std::size_t n = v.size();
    if (n < 64) {
      std::sort(v.begin(), v.end(), keyLess<K>);
      return;
    }
    Word differ = 0;
    for (const Key& k : v) differ |= k[0] ^ v[0][0];
    std::array<std::array<std::uint64_t, 256>, 8> count{};
    for (const Key& k : v)
      for (int d = 0; d < 8; ++d) ++count[d][(k[0] >> (8 * d)) & 0xff];
    buffer.resize(n);
    Key* from = v.data();
    Key* to = buffer.data();
    for (int d = 0; d < 8; ++d) {
      if (((differ >> (8 * d)) & 0xff) == 0) continue;
      std::uint64_t sum = 0;
      for (auto& c : count[d]) {
        const std::uint64_t x = c;
        c = sum;
        sum += x;
      }
      for (std::size_t i = 0; i < n; ++i) to[count[d][(from[i][0] >> (8 * d)) & 0xff]++] = from[i];
      std::swap(from, to);
    }
    if (from != v.data()) std::memcpy(v.data(), from, n * sizeof(Key));
  } else {
    buffer.resize(v.size());
    sortWide<K>(v.data(), buffer.data(), v.size());
  }
}

}  // namespace cairn::verifier::key_coding
