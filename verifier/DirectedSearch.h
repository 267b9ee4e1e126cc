#pragma once
// A directed search for counterexamples too deep for breadth-first search and BMC: many single
// walks from the marker, each attaching one permitted site after another through the rule set's
// own attachable() and attach() (the one definition explicit search and replay use), until the
// structure is complete or a state violates a property of SPEC §3. Each walk follows a policy
// that orders the permitted sites (random, most neighbours first, row by row or column by column
// outward from the marker, along the line of the last block), with a share of uniformly random
// choices; the policies are tried in turn, each walk with its own seed.
//
// Why walks: a dead end of the literal `alg2` on a U closes only after its whole base is built
// row by row (79 attachments on the 208-cell U), and on the 459-cell spiral no explicit key holds
// the state. A walk keeps one state, of any width the rule set takes, and reaches depth n in n
// steps.
//
// What it promises. A counterexample it returns is a trace of permitted attachments ending in a
// violating state, replayed under the rule set (verifier/Replay.h) before it is returned; it is
// not shown to be shortest (Counterexample::shortest is false). Finding none proves nothing: the
// result is then `incomplete` with the limit that stopped it. Deterministic for a given seed and
// walk count (the time limit and the cancellation flag only cut it short).
//
// Thread safety: one call runs on the calling thread; the rule set is shared read-only.

#include <atomic>
#include <cstdint>
#include <optional>

#include "geometry/ShapeMap.h"
#include "verifier/Explorer.h"
#include "verifier/RuleSet.h"
#include "verifier/SearchLimits.h"

namespace cairn::verifier {

struct DirectedSearchOptions {
  std::uint64_t seed = 1;
  // Walks to try; 0: until the time limit or the cancellation flag.
  std::uint64_t maxWalks = 0;
  double timeLimitSeconds = 0;  // 0: none
  const std::atomic<bool>* cancel = nullptr;
};

struct DirectedSearchResult {
  // Counterexample, or Incomplete with `limit` (never Correct).
  Verdict verdict = Verdict::Incomplete;
  Limit limit = Limit::None;
  std::optional<Counterexample> counterexample;
  std::uint64_t walks = 0;        // walks started
  std::uint64_t attachments = 0;  // attachments made over all walks
  double seconds = 0;
};

// \pre rules was built for `design` (same marker); design.size() <= kMaxVerifierCells.
// Throws std::logic_error if a trace it found does not replay (a bug, never a result).
DirectedSearchResult searchDirected(const geometry::ShapeMap& design, const RuleSet& rules,
                                    const DirectedSearchOptions& options);

}  // namespace cairn::verifier
