#pragma once
// Exhaustive verification of a rule set on a design (SPEC §3): the non-template facade over the
// layered search. It picks the key width for the design (1 word up to 64 cells, 2, 4 or 8 words
// up to 512; wider keys with protocol state), runs the search, and turns the counterexample path
// into marker-relative cells.
//
// Counting conventions (SPEC §4), also in the README:
// - `states` counts distinct partial structures P (layer 0, the marker alone, included);
//   `protocolStates` counts distinct (P, protocol state) pairs and equals `states` for rule sets
//   without protocol state;
// - `transitions` counts (state, attachable site) pairs over the states checked, per protocol
//   state; the violation counts likewise count states (protocol states) per property;
// - by default the search stops after the first layer that holds a violation, having checked that
//   whole layer; with exploreAll it expands every reachable state, violating or not, to the end,
//   so that every count is a total (what SPIN explores).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "verifier/Property.h"
#include "verifier/RuleSet.h"
#include "verifier/SearchTypes.h"
#include "verifier/Violation.h"

namespace cairn::verifier {

enum class Verdict { Correct, Counterexample, Incomplete };

// "correct", "counterexample", "incomplete" (JSON `verdict`).
std::string_view toString(Verdict v);

struct Counterexample {
  Property kind;                          // the violation named (primaryViolation)
  std::vector<Violation> violations;      // every violation of the final state, kind first
  std::vector<geometry::Cell> trace;      // the attachments, in order, marker-relative
  std::vector<geometry::Cell> structure;  // the final partial structure, row-major
  // The cells of the named violation (Violation::cells of `kind`).
  const std::vector<geometry::Cell>& cells() const { return violations.front().cells; }
};

struct Verification {
  std::string rules;
  Verdict verdict = Verdict::Incomplete;
  bool protocol = false;  // the rule set carries protocol state
  SearchStats stats;
  std::optional<Counterexample> counterexample;
};

// Verifies `rules` (built for `design`) on `design`. Throws std::length_error when the design is
// too large for the verifier (more than kMaxVerifierCells cells or too much protocol state).
// \pre rules was made by a RuleSetInfo for this very design (same marker).
Verification explore(const geometry::ShapeMap& design, const RuleSet& rules,
                     std::string_view rulesName, const SearchOptions& options);

}  // namespace cairn::verifier
