#pragma once
// A partial structure P (SPEC §1) as a set of design-cell indices: bit i stands for
// ShapeMap::cells()[i]. Words are 64-bit; the explorer instantiates fixed widths (1 word for up to
// 64 cells, more for larger designs), rule sets see a runtime-sized view.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>

namespace cairn::verifier {

using Word = std::uint64_t;

inline constexpr std::size_t wordsFor(std::size_t cells) { return (cells + 63) / 64; }

// Read-only view of a cell set of `words.size()` words.
struct CellSetView {
  std::span<const Word> words;
  bool test(std::size_t i) const { return (words[i >> 6] >> (i & 63)) & 1u; }
  std::size_t count() const {
    std::size_t n = 0;
    for (Word w : words) n += static_cast<std::size_t>(std::popcount(w));
    return n;
  }
};

// Writable view, same layout.
struct CellSetRef {
  std::span<Word> words;
  void set(std::size_t i) const { words[i >> 6] |= Word{1} << (i & 63); }
  void reset(std::size_t i) const { words[i >> 6] &= ~(Word{1} << (i & 63)); }
  void clear() const {
    for (Word& w : words) w = 0;
  }
  operator CellSetView() const { return {words}; }
};

}  // namespace cairn::verifier
