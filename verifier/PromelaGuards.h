#pragma once
// What a rule set's Promela writer (RuleSetInfo::promelaAttachable, verifier/RuleSet.h) builds
// its guard from: boolean Promela expressions over the cell bits of the model that
// verifier/PromelaExport.cpp writes (`c<i>` is 1 when design cell i holds a block), written from
// SPEC §3's wording and sharing no code with the explorer (see PromelaExport.h).
//
// A rule set's writer returns the expression `attachable<i>` stands for: true exactly when a
// block may be attached at design cell i next. It must be false where cell i holds a block.

#include <string>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"

namespace cairn::verifier {

// A boolean Promela expression; "1" and "0" are the constants, which the combinators fold
// away so that the guards stay readable (a site with no western cell gets no western term).
// Operands are atoms (c12) or parenthesised, so a prefix `!` binds correctly.
struct PromelaExpr {
  std::string text;
  bool isTrue() const { return text == "1"; }
  bool isFalse() const { return text == "0"; }
};

inline const PromelaExpr kPromelaTrue{"1"};
inline const PromelaExpr kPromelaFalse{"0"};

PromelaExpr anyOf(const std::vector<PromelaExpr>& terms);
PromelaExpr allOf(const std::vector<PromelaExpr>& terms);
PromelaExpr notOf(const PromelaExpr& e);

class PromelaGuards {
 public:
  explicit PromelaGuards(const geometry::ShapeMap& design) : s_(design) {}

  const geometry::ShapeMap& design() const { return s_; }
  // "Design cell i holds a block": its bit.
  PromelaExpr cell(int i) const;
  // "c holds a block": its bit, or false outside the design (P is a subset of S).
  PromelaExpr cellAt(geometry::Cell c) const;
  // "The cell next to cell i in direction d holds a block".
  PromelaExpr neighbourOf(int i, geometry::Direction d) const;
  // SPEC §3, `physical`: cell i has blocks on two opposite sides.
  PromelaExpr blockedAt(int i) const;
  // SPEC §3, `adjacent`, as the terms of a conjunction: cell i is empty; a neighbour holds a
  // block. (Terms, so that a rule set adds its own to one flat conjunction.)
  std::vector<PromelaExpr> adjacentTerms(int i) const;
  // Some block of P lies in the maximal run of design cells through cell i along `along`
  // (East: its row, North: its column), beyond i's two neighbours on the run.
  PromelaExpr lineHoldsBlockBeyondNeighbours(int i, geometry::Direction along) const;

 private:
  const geometry::ShapeMap& s_;
};

}  // namespace cairn::verifier
