#pragma once
// The `alg2-fixed` rule set: Alg 2's block protocol (verifier/rules/Alg2.h) with one correction.
//
// Read literally, a new block copies f of its neighbour's face even when that face is `closed`
// only because the site beyond it is not in the design. The new block's face then borders a run
// (row or column) that the neighbour's face knows nothing about, and it is closed for good: on
// the L-tromino the literal protocol dead-ends after one attachment. alg2-fixed sets such a face
// `open` instead. In a hole-free design that run holds no block yet (docs/rules-alg1-alg2.md
// gives the argument), so `open` is what the whole-row criterion says; the exhaustive checks
// recorded there find alg2-fixed reaching exactly the states and transitions of `row`.

#include "verifier/RuleSet.h"

namespace cairn::verifier {

RuleSetInfo alg2FixedRuleSet();

}  // namespace cairn::verifier
