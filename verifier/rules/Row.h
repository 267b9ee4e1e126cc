#pragma once
// The `row` rule set (SPEC §3): physical, and every block next to the site agrees, as in Alg 2's
// criterion with knowledge of the whole row: "two separated blocks must not be attached in the
// same row if all sites between them are meant to be occupied" (Section IV, Fig. 2B).
//
// A neighbour across a north or south face agrees when no cell of the site's row (the maximal
// run of design cells along x containing it; a design-empty cell ends the run, a deliberate gap)
// holds a block, or when the site already has a block east or west of it; a neighbour across an
// east or west face likewise with the site's column and the sites north and south of it.
//
// In masks: a site whose neighbours all lie north/south needs an empty row, one whose neighbours
// all lie east/west needs an empty column, and a site with neighbours on both axes (a corner) is
// always agreed to, unless blocked.

#include "verifier/RuleSet.h"

namespace cairn::verifier {

RuleSetInfo rowRuleSet();

}  // namespace cairn::verifier
