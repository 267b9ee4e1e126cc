#pragma once
// The delta encoding of a sorted run of search keys (std::array<Word, K>), shared by the layered
// search's compressed layers (verifier/LayeredSearch.h) and the distributed driver's stored
// layers, messages and checkpoints (verifier/DistributedSearch.cpp): per key, the index of the
// first word that differs from the previous key (omitted for one-word keys), the difference in
// that word as a varint, then the later words as varints. About 2 bytes a state on square designs.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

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

}  // namespace cairn::verifier::key_coding
