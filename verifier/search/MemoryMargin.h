#pragma once
// The one memory margin of the explicit searches. --max-memory bounds the process (verifier/
// MemoryBudget.h), and a search compares its resident set with the limit only at its polling
// points; after it decides to stop it still works (it finishes checking the layer, walks a
// counterexample back, assembles its result). So a search stops once its resident set reaches
// the limit less this margin.
//
// The value, a 32nd of the limit but at most 4 MB: what a search does after stopping does not
// grow with the limit (a few decoded segments, one path, the result), and the layered search
// polls every 64 blocks (256 KB), so 4 MB covers both many times over on any limit; a small
// limit (tests run at a few tens of MB, of which the binary holds several) keeps all but a
// 32nd usable rather than losing a fixed share to the margin.

#include <algorithm>
#include <cstdint>

#include "verifier/MemoryBudget.h"

namespace cairn::verifier::search {

// \pre limitBytes != 0 (0 is "no limit", which has no margin).
constexpr std::uint64_t memoryMarginBytes(std::uint64_t limitBytes) {
  return std::min(limitBytes / 32, std::uint64_t{4} << 20);
}

// The resident set at which a search under `limitBytes` stops: the limit less the margin.
constexpr std::uint64_t memoryStopBytes(std::uint64_t limitBytes) {
  return limitBytes - memoryMarginBytes(limitBytes);
}

// Whether the process's resident set has reached the stop point, less `headroomBytes` more it
// is about to allocate; never for a limit of 0.
inline bool nearMemoryLimit(std::uint64_t limitBytes, std::uint64_t headroomBytes = 0) {
  if (limitBytes == 0) return false;
  const std::uint64_t stop = memoryStopBytes(limitBytes);
  return residentAtLeast(stop > headroomBytes ? stop - headroomBytes : 0);
}

}  // namespace cairn::verifier::search
