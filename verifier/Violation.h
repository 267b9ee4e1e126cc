#pragma once
// The violations of one partial structure, with the cells a person needs to see (SPEC §3):
// a blocked site with its two opposite blocks, every trapped site, the sites a dead end leaves.

#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "verifier/DesignMasks.h"
#include "verifier/PartialStructure.h"
#include "verifier/Property.h"

namespace cairn::verifier {

struct Violation {
  Property kind;
  // blocked: the site first, then its two opposite blocks (west/east or south/north);
  // trapped: every trapped site; dead end: every site of S \ P. Marker-relative, row-major
  // after the first cell.
  std::vector<geometry::Cell> cells;
};

// Every property `p` violates, in the order of kProperties. `anyAttachable` says whether the
// rule set (with its protocol state) permits any site; it decides the dead end.
// \pre masks was built from design; p has at least masks.words() words.
std::vector<Violation> violationsOf(const geometry::ShapeMap& design, const DesignMasks& masks,
                                    CellSetView p, bool anyAttachable);

// The cells of a set, row-major. \pre set has at least wordsFor(design.size()) words
std::vector<geometry::Cell> cellsOf(const geometry::ShapeMap& design, CellSetView set);

}  // namespace cairn::verifier
