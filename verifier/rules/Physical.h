#pragma once
// The `physical` rule set (SPEC §3): adjacent, and not blocked, i.e. the site does not have
// blocks on two opposite sides, where a robot could not manoeuvre a block in (the paper's
// conservative physical assumption, Fig. 2A). It still lets two separated blocks start in one
// row, which leads to the unfillable gap of Fig. 2B.

#include "verifier/RuleSet.h"

namespace cairn::verifier {

RuleSetInfo physicalRuleSet();

}  // namespace cairn::verifier
