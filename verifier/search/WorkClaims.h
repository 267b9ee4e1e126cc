#pragma once
// How much of a phase's remaining work one thread takes at a time. A thread that takes its last
// claim keeps the others waiting at the phase's barrier until it is done, so claims shrink as
// the work left shrinks (guided self-scheduling): large while much is left, which keeps the
// shared counter cold, and one unit each once only a few rounds of claims are left, so that the
// threads finish within about one unit of each other rather than within one full claim.
//
// Contract:
//   - claimSize(left, threads, most) is in [1, most] for every left, and 1 whenever
//     left < kClaimRounds * threads: the last units are handed out one by one.
//   - It is non-decreasing in `left`.
//   - Only how the work is split depends on it, never what is computed: the callers' results are
//     independent of which thread took which unit.

#include <algorithm>
#include <cstddef>

namespace cairn::verifier::search {

// A claim is at most 1 / kClaimRounds of each thread's share of the work left.
inline constexpr std::size_t kClaimRounds = 4;

// \pre threads >= 1, most >= 1
constexpr std::size_t claimSize(std::size_t left, unsigned threads, std::size_t most) {
  const std::size_t share = left / (kClaimRounds * std::max(1u, threads));
  return std::clamp<std::size_t>(share, 1, std::max<std::size_t>(1, most));
}

}  // namespace cairn::verifier::search
