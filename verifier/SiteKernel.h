#pragma once
// A direct entry point into a rule set that is a function of P alone and computed from the
// design's neighbour masks (verifier/rules/MaskRuleSet.h), for the explorer's model
// (verifier/StructureModel.h) at one width of K words. The model computes the neighbour masks
// once, for its own blocked check, and hands them to the rule; and the call skips what
// RuleSet::attachable() costs per state beside the rule itself: the width dispatch and the copies
// in and out through CellSetView and CellSetRef.
//
// Contract: sites(p, masks.neighbours(p)) is the set attachable() writes for p, where p has the
// design's own width (masks.words() == K) and `masks` are the design's DesignMasks. Thread safety
// as RuleSet's: callable from several threads at once.

#include <cstddef>

#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"

namespace cairn::verifier {

template <std::size_t K>
class SiteKernel {
 public:
  virtual CellBits<K> kernelSites(const CellBits<K>& p, const Neighbours<K>& n) const = 0;

 protected:
  ~SiteKernel() = default;
};

}  // namespace cairn::verifier
