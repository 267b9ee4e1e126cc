#pragma once
// A set of design-cell indices of compile-time width: K 64-bit words, bit i standing for
// ShapeMap::cells()[i] (the layout of PartialStructure.h). The explorer and the built-in rule sets
// instantiate it for a few widths so that every operation unrolls into straight-line code with no
// allocation; everything here is constexpr-friendly and branch-free where it matters.

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

#include "verifier/PartialStructure.h"

namespace cairn::verifier {

template <std::size_t K>
struct CellBits {
  std::array<Word, K> w{};

  static CellBits fromView(CellSetView v) {
    CellBits b;
    for (std::size_t i = 0; i < K; ++i) b.w[i] = v.words[i];
    return b;
  }
  void store(CellSetRef out) const {
    for (std::size_t i = 0; i < K; ++i) out.words[i] = w[i];
  }
  CellSetView view() const { return {std::span<const Word>(w.data(), K)}; }

  bool test(std::size_t i) const { return (w[i >> 6] >> (i & 63)) & 1u; }
  void set(std::size_t i) { w[i >> 6] |= Word{1} << (i & 63); }
  void reset(std::size_t i) { w[i >> 6] &= ~(Word{1} << (i & 63)); }

  bool any() const {
    Word a = 0;
    for (std::size_t i = 0; i < K; ++i) a |= w[i];
    return a != 0;
  }
  bool none() const { return !any(); }
  bool intersects(const CellBits& o) const { return (*this & o).any(); }
  std::size_t count() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < K; ++i) n += static_cast<std::size_t>(std::popcount(w[i]));
    return n;
  }

  friend CellBits operator&(const CellBits& a, const CellBits& b) {
    CellBits r;
    for (std::size_t i = 0; i < K; ++i) r.w[i] = a.w[i] & b.w[i];
    return r;
  }
  friend CellBits operator|(const CellBits& a, const CellBits& b) {
    CellBits r;
    for (std::size_t i = 0; i < K; ++i) r.w[i] = a.w[i] | b.w[i];
    return r;
  }
  friend CellBits operator^(const CellBits& a, const CellBits& b) {
    CellBits r;
    for (std::size_t i = 0; i < K; ++i) r.w[i] = a.w[i] ^ b.w[i];
    return r;
  }
  // a & ~b, the one negation the rules need (a plain ~ would set bits beyond the design).
  friend CellBits andNot(const CellBits& a, const CellBits& b) {
    CellBits r;
    for (std::size_t i = 0; i < K; ++i) r.w[i] = a.w[i] & ~b.w[i];
    return r;
  }
  CellBits& operator|=(const CellBits& o) { return *this = *this | o; }
  CellBits& operator&=(const CellBits& o) { return *this = *this & o; }
  // Word by word: the defaulted operator would compare through memcmp.
  friend bool operator==(const CellBits& a, const CellBits& b) {
    Word d = 0;
    for (std::size_t i = 0; i < K; ++i) d |= a.w[i] ^ b.w[i];
    return d == 0;
  }

  // Bit i of the result is bit i + s of this (towards lower indices). \pre s < 64 * K
  CellBits shiftedDown(std::size_t s) const {
    CellBits r;
    const std::size_t q = s >> 6, b = s & 63;
    for (std::size_t i = 0; i + q < K; ++i) {
      Word v = w[i + q] >> b;
      if (b != 0 && i + q + 1 < K) v |= w[i + q + 1] << (64 - b);
      r.w[i] = v;
    }
    return r;
  }
  // Bit i of the result is bit i - s of this (towards higher indices). \pre s < 64 * K
  CellBits shiftedUp(std::size_t s) const {
    CellBits r;
    const std::size_t q = s >> 6, b = s & 63;
    for (std::size_t i = K; i-- > q;) {
      Word v = w[i - q] << b;
      if (b != 0 && i > q) v |= w[i - q - 1] >> (64 - b);
      r.w[i] = v;
    }
    return r;
  }

  // Calls f(index) for every member, in increasing order.
  template <class F>
  void forEach(F&& f) const {
    for (std::size_t i = 0; i < K; ++i)
      for (Word v = w[i]; v != 0; v &= v - 1)
        f(i * 64 + static_cast<std::size_t>(std::countr_zero(v)));
  }
  // Smallest member. \pre any()
  std::size_t first() const {
    for (std::size_t i = 0; i < K; ++i)
      if (w[i] != 0) return i * 64 + static_cast<std::size_t>(std::countr_zero(w[i]));
    return 64 * K;
  }
};

}  // namespace cairn::verifier
