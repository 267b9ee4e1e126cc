#pragma once
// The circuit encoding of the `alg1` rule set (RuleSetInfo::encodeAttachable): an
// over-approximation of the sites where a robot running Alg 1 attaches, built from tests of the
// cells around each site only. See Alg1Circuit.cpp for the encoding and the argument that it is
// sound, and docs/rules-alg1-alg2.md.

#include <cstddef>
#include <string>
#include <string_view>

#include "geometry/ShapeMap.h"

namespace cairn::verifier {

namespace symbolic {
struct SiteEncoding;  // verifier/symbolic/SiteEncoding.h
}

// How many corners back (beyond the walls between them) the encoding follows the robot's
// seen-row-start flag before it assumes the flag may be set.
inline constexpr std::size_t kAlg1FlagCorners = 4;
// The same for a coarse circuit (SiteEncoding::coarse): the flag is cut sooner, so it is true in
// more states (each cut replaces a look further back by "true", and the attach test only grows
// with the flag), and an invariant proved with the default depth is usually still preserved
// (the alg1 certificates of bench/induction_real_size.sh: all of them) at a fraction of the
// solver's work.
inline constexpr std::size_t kAlg1CoarseFlagCorners = 1;

// Fills e.attachable. Throws std::invalid_argument for a variant `make` refuses, and for 1A on a
// design where the start site can lie inside a hole of a partial structure (the robot then
// cannot reach its start, which no local test sees).
void encodeAlg1Attachable(symbolic::SiteEncoding& e);

// The second of those refusals without the encoding (RuleSetInfo::circuitObstacle): why 1A has
// no circuit for `design`, or "" (every other variant, and 1A whose start stays outside).
std::string alg1CircuitObstacle(const geometry::ShapeMap& design, std::string_view variant);

}  // namespace cairn::verifier
