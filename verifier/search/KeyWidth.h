#pragma once
// The one place where a key's runtime width (in 64-bit words) becomes a compile-time one. Every
// explicit search is a template over its key width, so that keys are plain arrays the compiler
// can unroll; a driver computes the width a design needs (StructureModel<1>::keyWordsFor) and
// hands the generic part of its work to withKeyWidth, which instantiates it once per supported
// width.
//
// The supported widths are the powers of two up to a driver's Max and, when Max >= 4, three:
// designs of 129-192 cells without protocol state need three words (paddedWordsFor), and on
// those the key's width is most of a search's cost (moves, hashes, the sort), so rounding them
// up to four would cost every driver a third more key bytes. Keys with protocol state are
// always a power of two wide (keyWordsFor), so three words only ever carry a bare structure.
//
// Contract: withKeyWidth<Max>(words, f) calls f(std::integral_constant<std::size_t, K>{}) for
// the smallest supported K (1, 2, 3, 4, 8, ... Max) with K >= words, and returns what f returns.
// A width beyond Max throws KeyTooWide, whose text is the one message for that case. Max bounds
// the code a driver instantiates: a driver meant for small designs passes a smaller one and
// checks fitsKeyWidth first.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace cairn::verifier::search {

// The widest key any search instantiates: 64 words, 512 bytes.
inline constexpr std::size_t kMaxKeyWords = 64;

// A design and rule set whose states need keys wider than the searches instantiate.
class KeyTooWide : public std::length_error {
 public:
  KeyTooWide(std::size_t protocolBytes, std::size_t cells)
      : std::length_error("the rule set's protocol state (" + std::to_string(protocolBytes) +
                          " bytes) on a design of " + std::to_string(cells) +
                          " cells needs keys wider than the verifier's " +
                          std::to_string(kMaxKeyWords * 8) + " bytes") {}
};

// Whether withKeyWidth<Max> takes `words`.
template <std::size_t Max = kMaxKeyWords>
constexpr bool fitsKeyWidth(std::size_t words) {
  return words <= Max;
}

// \pre words >= 1. protocolBytes and cells only word the error.
template <std::size_t Max = kMaxKeyWords, std::size_t K = 1, class F>
decltype(auto) withKeyWidth(std::size_t words, std::size_t protocolBytes, std::size_t cells,
                            F&& f) {
  static_assert(K <= Max && (Max & (Max - 1)) == 0, "Max is a power of two");
  // Three words lies between the powers of two 2 and 4: it is reached on the way to 4.
  if constexpr (K == 4) {
    if (words == 3) return f(std::integral_constant<std::size_t, 3>{});
  }
  if constexpr (K == Max) {
    if (words > K) throw KeyTooWide(protocolBytes, cells);
    return f(std::integral_constant<std::size_t, K>{});
  } else {
    if (words <= K) return f(std::integral_constant<std::size_t, K>{});
    return withKeyWidth<Max, 2 * K>(words, protocolBytes, cells, static_cast<F&&>(f));
  }
}

// The exact match with a widening fallback, for code that reads data already laid out with
// `words` words (a rule set handed a caller's cell set) and so cannot pad it to the next width:
// withExactKeyWidth<Max>(words, f, widen) calls f(std::integral_constant<std::size_t, K>{}) when
// `words` is one of the supported widths (1, 2, 3, 4, 8, ... Max) itself, and widen() for any other
// width (between two supported ones, or beyond Max), returning what the one called returns.
// Both must return the same type.
template <std::size_t Max = kMaxKeyWords, std::size_t K = 1, class F, class G>
decltype(auto) withExactKeyWidth(std::size_t words, F&& f, G&& widen) {
  static_assert(K <= Max && (Max & (Max - 1)) == 0, "Max is a power of two");
  if (words == K) return f(std::integral_constant<std::size_t, K>{});
  // Three words is the one width between powers of two that layouts use (paddedWordsFor: designs
  // of 129-192 cells), so data laid out with it runs at its own width, not widened to eight.
  if constexpr (K == 4) {
    if (words == 3) return f(std::integral_constant<std::size_t, 3>{});
  }
  if constexpr (K == Max) {
    return widen();
  } else {
    if (words < K) return widen();
    return withExactKeyWidth<Max, 2 * K>(words, static_cast<F&&>(f), static_cast<G&&>(widen));
  }
}

}  // namespace cairn::verifier::search
