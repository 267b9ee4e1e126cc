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

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "geometry/SquareSymmetry.h"
#include "verifier/Property.h"
#include "verifier/RuleSet.h"
#include "verifier/SearchTypes.h"
#include "verifier/Violation.h"

namespace cairn::verifier {

struct DesignSymmetry;

enum class Verdict { Correct, Counterexample, Incomplete };

// "correct", "counterexample", "incomplete" (JSON `verdict`).
std::string_view toString(Verdict v);

struct Counterexample {
  Property kind;                          // the violation named (primaryViolation)
  std::vector<Violation> violations;      // every violation of the final state, kind first
  std::vector<geometry::Cell> trace;      // the attachments, in order, marker-relative
  std::vector<geometry::Cell> structure;  // the final partial structure, row-major
  // Breadth-first search finds a shortest trace (SPEC §3); a directed search
  // (verifier/DirectedSearch.h) finds one whose minimality is not established.
  bool shortest = true;
  // The cells of the named violation (Violation::cells of `kind`).
  const std::vector<geometry::Cell>& cells() const { return violations.front().cells; }
};

// What a symmetry-reduced search (exploreSymmetric) explored. Verification::stats then holds the
// counts of the unreduced search (each canonical state counted with the size of its orbit: what
// explore() gives), and these the canonical states themselves.
struct SymmetryReduction {
  std::vector<geometry::Symmetry> group;       // identity first
  std::vector<geometry::Symmetry> generators;  // of the group
  std::uint64_t states = 0, protocolStates = 0, transitions = 0;
  std::array<std::uint64_t, 3> violations{};
  std::vector<std::uint64_t> layerStates;
};

struct Verification {
  std::string rules;
  Verdict verdict = Verdict::Incomplete;
  bool protocol = false;  // the rule set carries protocol state
  SearchStats stats;
  std::optional<Counterexample> counterexample;
  std::optional<SymmetryReduction> symmetry;  // with exploreSymmetric only
};

// Verifies `rules` (built for `design`) on `design`. Throws std::length_error when the design is
// too large for the verifier (more than kMaxVerifierCells cells or too much protocol state).
// \pre rules was made by a RuleSetInfo for this very design (same marker).
Verification explore(const geometry::ShapeMap& design, const RuleSet& rules,
                     std::string_view rulesName, const SearchOptions& options);

// explore(), visiting one canonical state per orbit of `symmetry` (verifier/SymmetricModel.h):
// the same verdict and, in `stats`, the same counts as explore(); the explored counts in
// `symmetry`. The counterexample is expanded back to a real trace of the plain rule set on this
// design (it is as short as explore()'s, but may be another one, and may name another violation
// when the violating layer holds several kinds). The limits apply to the search as it runs:
// --max-states counts canonical states. Throws as explore() does.
// \pre symmetry = symmetryFor(design, ..., rules) (verifier/DesignSymmetry.h)
Verification exploreSymmetric(const geometry::ShapeMap& design, const RuleSet& rules,
                              std::string_view rulesName, const SearchOptions& options,
                              const DesignSymmetry& symmetry);

}  // namespace cairn::verifier
