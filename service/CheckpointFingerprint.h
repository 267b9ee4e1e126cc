#pragma once
// The fingerprint of a distributed search's checkpoint (verifier/DistributedSearch.h's
// DistributedOptions::fingerprint): what the checkpoint was written for, compared field by field
// on --resume so that a checkpoint of another design, rule set, variant, --explore-all or cairn
// is refused with the first field that differs.

#include <string>

#include "geometry/ShapeMap.h"

namespace cairn::service {

// "key=value" lines: this cairn's version, the design's size and a hash (FNV-1a) of its cells
// about the marker and its marker edge, the rule set's name, the variant ("none" when empty) and
// --explore-all.
std::string checkpointFingerprint(const geometry::ShapeMap& design, const std::string& rules,
                                  const std::string& variant, bool exploreAll);

}  // namespace cairn::service
