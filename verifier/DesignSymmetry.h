#pragma once
// Symmetry reduction for one design (`verify --symmetry`): the symmetries of the square that map
// the design onto itself about its marker, fix the marker, and leave the rule set's verdicts
// unchanged, so that the search need only visit one partial structure per orbit.
//
// A rule set is *invariant* under a symmetry g when it treats g(P) on g(S) as it treats P on S
// (permits g(c) exactly where it permits c, and, with protocol state, maps g(protocol) to
// g(next protocol)). When g also maps S onto itself about the marker, g permutes the reachable
// states and preserves the three properties (they are defined by opposite sides and by
// connectivity, which every symmetry keeps), so a state and its image have the same verdict and
// the same successors up to g. Which rule set is invariant under what, from how each is defined:
// - adjacent, physical, row: all eight (row treats rows and columns alike, and both ends of a
//   run alike);
// - alg2, alg2-fixed: all eight; their protocol state (face states) is mapped block by block and
//   face by face (RuleSet::mapProtocol); the row lock travels both ways along a line;
// - alg1 1B/1C: the four rotations only: the robot follows the perimeter counterclockwise, which a
//   reflection makes clockwise (tests/test_sweep.cpp shows the difference on mirror images);
// - alg1 1A: the rotations, turning the marker edge with the design (what `cairn sweep` uses);
//   but on one design the edge must stay where it is, and no rotation but the identity fixes
//   it, so symmetryFor() refuses 1A.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/ShapeMap.h"
#include "geometry/SquareSymmetry.h"
#include "verifier/RuleSet.h"

namespace cairn::verifier {

// The symmetries of the square under which the rule set `info` (alg1: `variant` "1A", "1B",
// "1C" or "" for 1B) is invariant (see above), identity first.
std::vector<geometry::Symmetry> invariantSymmetries(const RuleSetInfo& info,
                                                    std::string_view variant);

// A group of symmetries of one design about its marker, as permutations of its cells.
struct DesignSymmetry {
  std::vector<geometry::Symmetry> group;  // identity first, then in Symmetry index order
  std::vector<geometry::Symmetry> generators;  // a smallest generating set, greedily
  // cellImage[g][i]: the design index of group[g] applied to cell i (marker-relative).
  std::vector<std::vector<std::uint32_t>> cellImage;
  // compose[a][b]: the index of group[a] * group[b] (b first); inverse[a]: of its inverse.
  std::vector<std::vector<std::uint8_t>> compose;
  std::vector<std::uint8_t> inverse;

  std::size_t order() const { return group.size(); }
};

// The elements g of `candidates` with g(S) = S about the marker (cells taken marker-relative).
// \pre candidates is a subgroup of the square's symmetries, identity first
DesignSymmetry designSymmetry(const geometry::ShapeMap& design,
                              const std::vector<geometry::Symmetry>& candidates);

// For `verify --symmetry`: the symmetries of the design under which `rules` (made by `info` with
// `variant` for this design) is invariant. Throws std::invalid_argument saying why when the rule
// set admits no reduction (alg1 1A; protocol state the rule set cannot map). The group may be
// the identity alone: the design has no symmetry the rule set respects.
DesignSymmetry symmetryFor(const geometry::ShapeMap& design, const RuleSetInfo& info,
                           std::string_view variant, const RuleSet& rules);

// "rotate 90, reflect x -> -x" (the generators), or "identity" for the trivial group.
std::string describeGenerators(const DesignSymmetry& s);

}  // namespace cairn::verifier
