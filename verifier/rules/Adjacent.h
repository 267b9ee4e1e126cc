#pragma once
// The `adjacent` rule set (SPEC §3): any site next to the structure may take a block. The naive
// baseline: it ignores the physical constraint of Fig. 2A and the row rule of Fig. 2B, so it has
// counterexamples on every design with a 2 x 2 block of cells around a free site.

#include "verifier/RuleSet.h"

namespace cairn::verifier {

RuleSetInfo adjacentRuleSet();

}  // namespace cairn::verifier
