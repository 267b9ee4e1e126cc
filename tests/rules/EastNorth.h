#pragma once
// `east-north`, a rule set that exists for the tests only (tests/test_rule_plugin.cpp registers
// it with verifier::addTestRuleSet): it shows that a rule set with a circuit encoding and a
// Promela writer is added by its own files and one registry line, touching no engine.
//
// The rule: a site of S \ P is attachable when a block lies to its west or to its south, and it
// is not blocked (no blocks on two opposite sides). So blocks are only ever attached east or
// north of a block, which makes the rule chiral: it is invariant under the identity alone, and
// states no other symmetry (RuleSetInfo's default).
//
// It is correct on a bar whose marker is its western end, and has counterexamples on most
// designs with two rows (a block attached north of the bottom row can stand east of an empty
// site whose western neighbour already holds one).

#include "verifier/RuleSet.h"

namespace cairn::test {

verifier::RuleSetInfo eastNorthRuleSet();

}  // namespace cairn::test
