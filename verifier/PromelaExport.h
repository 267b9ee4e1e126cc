#pragma once
// A Promela model of the attachment state space of a design under one rule set (SPEC §3), for
// SPIN. The encoding is written from SPEC §3 directly and shares no code or tables with the
// explorer: agreeing state counts and verdicts between SPIN and `cairn verify` are then evidence
// that both implement the same semantics, not the same bug.
//
// What the model promises (the contract tests/test_promela.cpp checks):
// - SPIN's "states, stored" equals cairn's `states` plus kPromelaStateOffset (0, see
//   PromelaExport.cpp for why there are no bookkeeping states);
// - a full search (`pan -c0`) reports errors iff some reachable partial structure is a dead end,
//   has a blocked site or has a trapped site, and then `errors` is the number of (state, violated
//   property) pairs: each reachable state is checked once for each property.
// - dead ends are assertion violations (`assert(full)`), not SPIN's invalid end states, so the
//   model never deadlocks.

#include <string>
#include <string_view>
#include <vector>

#include "geometry/ShapeMap.h"

namespace cairn::verifier {

// SPIN's stored states minus cairn's `states` for every exported model.
inline constexpr long long kPromelaStateOffset = 0;

// The rule sets the export encodes (those with RuleSetInfo::promelaAttachable), in the order
// messages list them: registry order, then any test rule sets.
std::vector<std::string> promelaRuleNames();

// The Promela text for `design` under `rules`.
// \pre design has its marker at (0, 0) (every ShapeMap from the parser has).
// Throws std::invalid_argument when `rules` is not one of promelaRuleNames(), or when the design
// is empty or both sides of its bounding box exceed kMaxPromelaLane (the trapped check packs one
// line of the padded box into a Promela int).
std::string exportPromela(const geometry::ShapeMap& design, std::string_view rules);

// Longest bounding-box side the trapped check can pack into a 32-bit Promela int, padding and
// the one-cell shift included (28 + 2 padding cells + 1 shifted bit stay below bit 31).
inline constexpr int kMaxPromelaLane = 28;

}  // namespace cairn::verifier
