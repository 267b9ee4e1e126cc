#pragma once
// One encoding of (design, rule set) as a safety circuit (an Aig): what `cairn export-aiger`
// writes, what ABC's PDR and BMC read, and what the induction engine and the certificate checker
// reason about.
//
// State. One latch per design cell other than the marker ("the cell holds a block"; the marker
// is the constant true, it is in every state). For alg2 and alg2-fixed also two latches per
// face of every cell whose neighbour across that face is a design cell (the face state,
// FaceState's numbering: closed 00, open 01, corner 10, done 11); a face toward a non-design
// cell is closed in every reachable state, so it is the constant 00. Every latch starts 0 except
// the marker's faces, which start open. So a reachable circuit state is exactly an explicit
// state (P, protocol bytes), and state counts agree.
//
// Inputs. The attached site is chosen by ceil(log2 n) binary-coded inputs (the code is the
// cell's index in ShapeMap::cells()). Binary rather than one-hot: every input valuation then
// names at most one site, with no side constraint for the engines to carry, and there are only
// ~log n choice inputs. A code naming no attachable site (the marker, a block, a refused site, a
// number past the last cell) leaves the state unchanged: such stutter steps add no reachable
// state, so safety and state counts are unaffected.
//
// Trapped. `trapped` holds in a state iff some valuation of the region inputs names a non-empty
// set R of empty design cells, containing no cell that steps straight outside (a seed: on the
// bounding box's edge or beside an empty cell connected to the outside), closed under "an empty
// design neighbour is in R" and "an empty cell bordering the same enclosed hole is in R" (one
// hole input per hole says R reaches that hole). Such an R cannot be reached from outside, and
// the set of unreachable cells, when non-empty, is such an R; so ∃R is exactly DesignMasks::
// unreachable() being non-empty. The region inputs are free in every step, so `bad` reachable
// means: some reachable state has some R.
//
// Bad. The one output is dead end ∨ blocked ∨ trapped (SPEC §3).

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/ShapeMap.h"
#include "verifier/symbolic/Aig.h"

namespace cairn::verifier::symbolic {

class Deadline;  // verifier/symbolic/Cnf.h

struct Circuit {
  std::string rules;
  bool protocol = false;  // face latches (a rule set with RuleSetInfo::encodeFaces: alg2, alg2-fixed)
  // The attachable literals over-approximate the rule set (alg1: see verifier/rules/
  // Alg1Circuit.cpp): a proof holds for the rule set, a counterexample may be the
  // abstraction's own and must replay under the rule set before it is reported.
  bool overApproximate = false;
  // The certificate checker and induction's final questions encode each copy of the invariant's
  // definitions as full equivalences, not only the polarity its uses need: the encoder's choice
  // (SiteEncoding::fullDefinitions), by what its solver costs; both encodings are exact.
  bool fullDefinitions = false;
  // Built with buildCircuit's `coarse` and the encoder took it: every attachable literal is
  // implied by the default circuit's (more steps, never fewer), but it is cheaper to solve.
  bool coarser = false;
  Aig aig;
  std::vector<Lit> block;       // per design cell; kTrue for the marker
  std::vector<int> cellLatch;   // per design cell: its latch, -1 for the marker
  // face[cell][direction] = {bit 0, bit 1}; kFalse for faces without latches.
  std::vector<std::array<std::array<Lit, 2>, 4>> face;
  std::vector<Lit> attachable;  // per design cell
  std::vector<Lit> next;        // per design cell: block after the step
  std::vector<Lit> siteInputs;  // the binary code of the site, least significant bit first
  std::vector<Lit> region;      // per design cell; kFalse for cells that cannot be in R
  Lit deadEnd = kFalse, blocked = kFalse, trapped = kFalse, bad = kFalse;
  // Per design cell: that cell is a blocked site (blocked is their disjunction).
  std::vector<Lit> blockedSites;

  // The latch valuation of the explicit state (p, protocol bytes as Alg2 stores them; empty
  // for rule sets without protocol state).
  std::vector<bool> latchValues(const std::vector<bool>& p,
                                std::span<const std::uint8_t> protocol) const;
  // The input valuation choosing `site` (region inputs false).
  std::vector<bool> inputsChoosing(std::size_t site) const;
};

// The rule sets with a circuit encoding (RuleSetInfo::encodeAttachable, each in its rule set's
// own files): adjacent, physical, row, alg2, alg2-fixed, alg1, in registry order, then any test
// rule sets. `rules` may be a circuit key (below).
bool circuitSupports(std::string_view rules);
std::vector<std::string> circuitRuleSets();

// The name a circuit, its AIGER comment and its certificates carry: the rule set's name, and
// for a rule set that takes variants also the variant (the default when "" is given), as
// "alg1:1B". A certificate names one variant (1A's encoder refuses designs that 1B's takes).
std::string circuitKey(std::string_view rules, std::string_view variant);

// \pre design contains its marker. `rules` is a rule set's name or a circuit key ("alg1" means
// its default variant). Throws std::invalid_argument for a rule set without an encoding, or
// when the rule set's encoder refuses the design or variant (the message says why). With a
// budget, polls it every few hundred cells (LimitReached: a circuit of a million cells takes
// minutes and gigabytes to build).
Circuit buildCircuit(const geometry::ShapeMap& design, std::string_view rules,
                     Deadline* budget = nullptr);
// With `coarse`, the encoder may over-approximate the rule set more than the default circuit
// does where that is cheaper (Circuit::coarser says whether it did): an invariant whose every
// clause a step of the coarse circuit preserves is preserved by every step of the default one
// (its steps are a subset), which is what the certificate checker asks it for. Its dead-end
// output is not the default circuit's: ask dead ends of the default circuit.
Circuit buildCircuit(const geometry::ShapeMap& design, std::string_view rules, Deadline* budget,
                     bool coarse);

// Why buildCircuit would refuse `design` for the circuit key `rules` though the rule set has an
// encoding (RuleSetInfo::circuitObstacle), or "": known without building anything.
std::string circuitObstacle(const geometry::ShapeMap& design, std::string_view rules);

// Cells from which a robot steps straight outside, and the design cells bordering each enclosed
// hole (as DesignMasks computes them, without its 512-cell limit).
struct Exterior {
  std::vector<bool> seed;                         // per design cell
  std::vector<std::vector<std::size_t>> holes;    // design cells bordering each hole
};
Exterior exteriorOf(const geometry::ShapeMap& design);

}  // namespace cairn::verifier::symbolic
