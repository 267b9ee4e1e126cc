#pragma once
// What a rule set's own circuit encoder (RuleSetInfo::encodeAttachable, verifier/RuleSet.h) is
// given and what it returns: the design, the variant, the Aig being built and each design cell's
// block literal; it fills `attachable` with one literal per design cell. Circuit.cpp builds
// everything else (the site choice, the next-state functions, dead end, blocked, trapped).
//
// Contract. attachable[i] must hold in every state where the rule set lists cell i (an
// over-approximation is allowed: the circuit then has more behaviours than the rule set, so an
// invariant of the circuit covers the rule set's reachable states; see Circuit.h). It must be
// false for the marker and for cells holding a block. The encoder may only add and gates (the
// inputs and latches are declared before it runs), and throws std::invalid_argument when the
// design or variant cannot be encoded soundly (the message says why).

#include <span>
#include <string_view>
#include <vector>

#include "geometry/ShapeMap.h"
#include "verifier/symbolic/Aig.h"

namespace cairn::verifier::symbolic {

class Deadline;  // verifier/symbolic/Cnf.h

struct SiteEncoding {
  const geometry::ShapeMap& design;
  std::string_view variant;  // as RuleSetInfo::make takes it ("" for the default)
  Aig& aig;
  std::span<const Lit> block;        // per design cell; kTrue for the marker
  Deadline* budget = nullptr;        // polled every few hundred cells when set
  std::vector<Lit> attachable = {};  // the result, per design cell
};

}  // namespace cairn::verifier::symbolic
