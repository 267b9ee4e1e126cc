#pragma once
// The `alg1` rule set (SPEC §3): the sites where a robot running Alg 1 (lines 5–13, see
// verifier/Alg1Step.h) with exact position knowledge attaches its block.
//
// Variants (RuleSetInfo::make's `variant`):
// - "1A": the robot establishes its position at the marker's distinct edge: it starts on the site
//   beyond the marker's `marker-edge` face, heading so that the marker is on its left, with
//   seen-row-start false. It attaches at exactly one site, or at none when it would circle
//   forever (then the state has no successor: a dead end unless P = S).
//   The design must have `marker-edge` and the cell beyond that face must not be a design cell
//   (SPEC §2 `marker-edge`); otherwise make() throws std::invalid_argument.
// - "1B", "1C": the robot may establish its position at any perimeter site, with any heading
//   that has a block on its left; the successors are the union over those start poses. Both
//   variants give the same rule set here: with exact position knowledge they differ only in how
//   the position is obtained. "" (no variant given) means 1B.
// Perimeter sites are those of the outer contour only: the empty sites 4-connected, through
// cells outside P, to the outside. A robot arriving from outside cannot enter an empty region
// that P encloses, so those sites (trapped, a violation of their own) offer no start.

#include "verifier/RuleSet.h"

namespace cairn::verifier {

RuleSetInfo alg1RuleSet();

// Whether `site` (not a design cell) is 4-connected through non-design cells to the outside of
// the design's bounding box. Then it is outside every P ⊆ S too: 1A's start site is then on the
// outer contour of every partial structure.
bool alg1StartOutsideEveryStructure(const geometry::ShapeMap& design, geometry::Cell site);

// How 1B/1C find the union over start poses: by word operations on cell sets (Masks; designs
// of at most kMaxVerifierCells cells), by one round of the contour pose by pose (Walk) or
// crossing straight stretches where no pose adds a site eight poses a load (WalkCrossing), or
// by lines of the bounding box kept from the previous call (Lines; boxes of at most 62 x 62
// sites and designs of at most kMaxVerifierCells cells, else make() throws
// std::invalid_argument), or as suits the design (BySize, what make() does: Masks for designs
// of at most 64 cells, else Lines where the design fits, else the walk,
// crossing on long sides). All give the same sites on 4-connected structures (the explorer's);
// the choice is one of speed, and tests check each against robot runs.
enum class Alg1Union { BySize, Masks, Walk, WalkCrossing, Lines };
std::unique_ptr<RuleSet> makeAlg1AnyStart(const geometry::ShapeMap& design, Alg1Union method);

}  // namespace cairn::verifier
