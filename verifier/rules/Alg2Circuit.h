#pragma once
// The circuit encoding of the `alg2` and `alg2-fixed` rule sets (RuleSetInfo::encodeAttachable
// and encodeFaces): exact, the face states as latches (verifier/symbolic/Circuit.h), the site
// test and the face updates of verifier/rules/Alg2.h gate by gate.

namespace cairn::verifier {

namespace symbolic {
struct SiteEncoding;  // verifier/symbolic/SiteEncoding.h
}

// Both protocols: physical, and every adjacent block's face toward the site open or corner.
void encodeAlg2Attachable(symbolic::SiteEncoding& e);
// The face latches' next states, as alg2 (literal) and as alg2-fixed update them.
void encodeAlg2LiteralFaces(symbolic::SiteEncoding& e);
void encodeAlg2FixedFaces(symbolic::SiteEncoding& e);

}  // namespace cairn::verifier
